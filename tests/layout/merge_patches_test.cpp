#include "meshfit/layout/merge_patches.h"

#include <gtest/gtest.h>

#include "layout/layout_test_util.h"

namespace meshfit {
namespace {

using test::expect_same_layout;
using test::expect_valid_cover;

// A patch sharing exactly one curve with patch p.
PatchId neighbour(const PatchLayout& l, PatchId p) {
  for (const PatchSide& s : l.patch(p).sides) {
    const Curve& c = l.curve(s.curve);
    const PatchId q = s.forward ? c.right : c.left;
    if (q.valid() && detail::shared_curves(l, p, q).size() == 1) return q;
  }
  return PatchId();
}

void expect_refused(PatchLayout& l, PatchId a, PatchId b, const std::string& part) {
  const PatchLayout before = l;
  try {
    merge_triangles(l, a, b);
    ADD_FAILURE() << "merged " << a.value() << " and " << b.value();
  } catch (const EditRefused& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
  expect_same_layout(before, l);
}

}  // namespace

TEST(MergePatches, two_triangles_become_a_quad) {
  for (PatchLayout l : {test::octahedron(3), test::two_triangles()}) {
    // Given a triangle and a neighbour
    const PatchLayout before = l;
    const PatchId a(0), b = neighbour(l, a);
    ASSERT_TRUE(b.valid());
    const CurveId shared = detail::shared_curves(l, a, b)[0];
    // when they are merged
    merge_triangles(l, a, b);
    // then a is a quad of the other four sides, b and the shared curve are gone, the rest is as it was
    ASSERT_TRUE(l.patch(a).is_quad());
    EXPECT_FALSE(l.patch(b).alive);
    EXPECT_FALSE(l.curve(shared).alive);
    for (const PatchSide& s : l.patch(a).sides) EXPECT_NE(s.curve, shared);
    EXPECT_EQ(l.n_alive_corners(), before.n_alive_corners());
    EXPECT_EQ(l.n_alive_curves() + 1, before.n_alive_curves());
    for (std::size_t p = 0; p < l.patches().size(); ++p)
      if (PatchId(p) != a && PatchId(p) != b) {
        EXPECT_EQ(l.patches()[p].sides, before.patches()[p].sides) << "patch " << p;
      }
    expect_valid_cover(l);
  }
}

TEST(MergePatches, refusals_leave_the_layout_unchanged) {
  PatchLayout octa = test::octahedron(3);
  // Not adjacent: the octant opposite patch 0 shares no corner with it.
  PatchId far;
  for (std::size_t p = 1; p < octa.patches().size(); ++p)
    if (detail::shared_curves(octa, PatchId(0), PatchId(p)).empty()) far = PatchId(p);
  ASSERT_TRUE(far.valid());
  expect_refused(octa, PatchId(0), far, "share 0 curves");
  expect_refused(octa, PatchId(0), PatchId(0), "with itself");
  PatchLayout quads = test::four_quads();
  expect_refused(quads, PatchId(0), PatchId(1), "has 4 sides");
  // A merged quad and a triangle: not two triangles.
  const PatchId b = neighbour(octa, PatchId(0));
  merge_triangles(octa, PatchId(0), b);
  const PatchId c = neighbour(octa, PatchId(0));
  ASSERT_TRUE(c.valid());
  expect_refused(octa, PatchId(0), c, "has 4 sides");
  // Two hemispheres share all three curves of the equator.
  test::LayoutBuilder hb(test::make_mesh(shapes::icosphere(3)));
  const SurfaceMesh& m = hb.layout().base();
  CornerId eq[3];
  for (int i = 0; i < 3; ++i)
    eq[i] = hb.corner(test::nearest_vertex(m, Vec3(std::cos(2 * 3.14159265358979 * i / 3), std::sin(2 * 3.14159265358979 * i / 3), 0)));
  const test::Route walk = test::plane_route([](const Vec3&, const Vec3&) { return Vec3::Zero(); });
  hb.patch({eq[0], eq[1], eq[2]}, walk);
  hb.patch({eq[0], eq[2], eq[1]}, walk);
  PatchLayout halves = hb.finish();
  ASSERT_TRUE(validate_layout(halves).empty()) << test::list_violations(validate_layout(halves));
  expect_refused(halves, PatchId(0), PatchId(1), "share 3 curves");
  // Unknown ids are bad input, not a refused edit.
  EXPECT_THROW(merge_triangles(octa, PatchId(0), PatchId(99)), InvalidInputError);
}

}  // namespace meshfit
