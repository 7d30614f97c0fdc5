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

// Pairing every triangle leaves corners inside two patches (doublets, where the fits fold) on most
// dev meshes; the default pairing keeps every corner in three patches where that costs no split,
// and has no more doublets than the plain one on any of them, and none on some that had them.
TEST(QuadrangulateCorpus, the_default_pairing_leaves_fewer_corners_inside_two_patches) {
  std::size_t plain_total = 0, kept_total = 0, removed_everywhere = 0;
  for (const std::string& name : test::dev_corpus()) {
    SCOPED_TRACE(name);
    const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(name).string()).build.mesh);
    const PatchLayout rough = segment_layout(mesh).rough.layout;
    PatchLayout kept = rough, plain = rough;
    QuadrangulateOptions off;
    off.keep_corners_in_three = false;
    const QuadrangulateReport k = test::expect_quadrangulated(kept), p = test::expect_quadrangulated(plain, off);
    EXPECT_FALSE(p.corners_kept_in_three);
    EXPECT_EQ(p.doublets_merged, 0u);
    EXPECT_EQ(k.doublet_corners, doublet_corners(kept));
    EXPECT_LE(k.doublet_corners, p.doublet_corners);
    EXPECT_LE(k.triangles_split, p.triangles_split);
    plain_total += p.doublet_corners;
    kept_total += k.doublet_corners;
    removed_everywhere += p.doublet_corners > 0 && k.doublet_corners == 0;
  }
  EXPECT_LT(kept_total, plain_total);
  EXPECT_GE(removed_everywhere, 2u);
}

}  // namespace meshfit
