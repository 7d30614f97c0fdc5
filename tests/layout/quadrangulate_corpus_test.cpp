// quadrangulate on the automatic layout of every dev-corpus mesh.

#include "meshfit/layout/quadrangulate.h"

#include <gtest/gtest.h>

#include "layout/quad_check.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/load_mesh.h"
#include "support/test_support.h"

namespace meshfit {

TEST(QuadrangulateCorpus, every_dev_mesh_gets_an_all_quad_layout) {
  for (const std::string& name : test::dev_corpus()) {
    SCOPED_TRACE(name);
    const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(name).string()).build.mesh);
    PatchLayout layout = segment_layout(mesh).rough.layout;
    const QuadrangulateReport r = test::expect_quadrangulated(layout);
    std::cout << name << ": " << r.triangles_before << " triangles, " << r.quads_before << " quads -> " << r.pairs_merged
              << " pairs, " << r.triangles_walked << " walked through " << r.quads_walked << " quads, " << r.triangles_split << " split, " << r.quads_after << " quads; angles " << r.after.angle_min << ".."
              << r.after.angle_max << " (median " << r.after.angle_median << "), side ratio median " << r.after.ratio_median
              << " max " << r.after.ratio_max << "\n";
  }
}

}  // namespace meshfit
