// Edits on segmented dev-corpus meshes: every edit either gives a valid layout covering the mesh or
// is refused with the layout unchanged; never another error.

#include <iostream>

#include <gtest/gtest.h>

#include "edit_test_util.h"
#include "meshfit/layout/edit_corner.h"
#include "meshfit/layout/edit_curve.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/load_mesh.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

class EditCorpus : public testing::TestWithParam<std::string> {};

TEST_P(EditCorpus, edits_are_valid_or_refused_cleanly) {
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(GetParam()).string()).build.mesh);
  PatchLayout layout = segment_layout(mesh).rough.layout;
  const SurfaceMesh& m = layout.base();
  std::size_t applied = 0, refused = 0;
  auto attempt = [&](auto&& edit) {
    const PatchLayout before = layout;
    try {
      edit(layout);
      ++applied;
      test::expect_valid_cover(layout);
    } catch (const EditRefused&) {
      ++refused;
      test::expect_same_layout(layout, before);
    }
  };
  // Re-route a few interior curves through a point of their own path a third along it, and move a
  // few corners to a neighbouring vertex.
  std::size_t curves = 0, corners = 0;
  for (std::size_t k = 0; k < layout.curves().size() && curves < 4; ++k) {
    const Curve& c = layout.curves()[k];
    if (!c.alive || c.on_mesh_boundary() || c.path.size() < 6) continue;
    const Vec3 p = c.path[c.path.size() / 3].position(m);
    attempt([&](PatchLayout& l) { reroute_curve(l, CurveId(k), p); });
    ++curves;
  }
  for (std::size_t c = 0; c < layout.corners().size() && corners < 4; c += 3) {
    const Vertex v = test::corner_vertex(layout, CornerId(c));
    const Vec3 to = m.position(m.to_vertex(m.vertex_halfedge(v)));
    attempt([&](PatchLayout& l) { move_corner(l, CornerId(c), to); });
    ++corners;
  }
  EXPECT_GT(applied, 0u) << refused << " refused";
  RecordProperty("applied", static_cast<int>(applied));
  RecordProperty("refused", static_cast<int>(refused));
  std::cout << GetParam() << ": " << applied << " edits applied, " << refused << " refused\n";
}

INSTANTIATE_TEST_SUITE_P(Corpus, EditCorpus, testing::ValuesIn(test::dev_corpus()),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param.substr(0, p.param.find('.')); });

}  // namespace
}  // namespace meshfit
