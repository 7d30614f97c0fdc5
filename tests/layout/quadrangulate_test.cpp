#include "meshfit/layout/quadrangulate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "layout/layout_test_util.h"
#include "layout/quad_check.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {

using test::expect_quadrangulated;
using test::expect_same_layout;

//! What quadrangulate did with the triangles, and the quads it made.
struct Counts {
  std::size_t walked = 0, to_boundary = 0, quads_walked = 0, split = 0, quads_after = 0;
};
void expect_counts(const QuadrangulateReport& r, const Counts& c) {
  EXPECT_EQ(r.triangles_walked, c.walked);
  EXPECT_EQ(r.triangles_to_boundary, c.to_boundary);
  EXPECT_EQ(r.quads_walked, c.quads_walked);
  EXPECT_EQ(r.triangles_split, c.split);
  EXPECT_EQ(r.quads_after, c.quads_after);
}

//! The reports of quadrangulating copies of `start` with the walks (first) and without them.
std::pair<QuadrangulateReport, QuadrangulateReport> with_and_without_walks(const PatchLayout& start) {
  PatchLayout walked = start, split = start;
  QuadrangulateOptions o;
  o.walk_triangles = false;
  const QuadrangulateReport with = expect_quadrangulated(walked);
  return {with, expect_quadrangulated(split, o)};
}

}  // namespace

TEST(Quadrangulate, an_all_quad_layout_is_left_as_it_is) {
  PatchLayout l = test::four_quads();
  const PatchLayout before = l;
  const QuadrangulateReport r = expect_quadrangulated(l);
  expect_same_layout(before, l);
  EXPECT_EQ(r.pairs_merged + r.triangles_split, 0u);
  EXPECT_EQ(r.before.quads, 4u);
  EXPECT_NEAR(r.before.angle_min, 90.0, 1e-9);
  EXPECT_NEAR(r.before.angle_max, 90.0, 1e-9);
  EXPECT_NEAR(r.before.ratio_max, 1.0, 1e-12);
}

TEST(Quadrangulate, adjacent_triangles_are_paired) {
  for (PatchLayout l : {test::two_triangles(), test::octahedron(3)}) {
    const std::size_t triangles = l.n_alive_patches();
    const QuadrangulateReport r = expect_quadrangulated(l);
    // Both have perfect matchings: nothing is left over.
    EXPECT_EQ(r.pairs_merged, triangles / 2);
    EXPECT_EQ(r.triangles_split, 0u);
  }
}

TEST(Quadrangulate, preferred_curves_are_merged_across_first) {
  // Given the octahedron's 8 triangles and the 4 curves its default pairing merges across,
  const PatchLayout start = test::octahedron(3);
  PatchLayout by_shape = start;
  const QuadrangulateReport first = expect_quadrangulated(by_shape);
  ASSERT_EQ(first.merged_across.size(), 4u);
  const auto contains = [](const std::vector<CurveId>& v, CurveId k) { return std::find(v.begin(), v.end(), k) != v.end(); };
  // preferring those curves gives the same pairs,
  PatchLayout again = start;
  QuadrangulateOptions o;
  o.prefer_merge_across = [&](const PatchLayout&, CurveId k) { return contains(first.merged_across, k); };
  EXPECT_EQ(expect_quadrangulated(again, o).merged_across, first.merged_across);
  // and preferring a curve the default does not merge across merges across it.
  std::optional<CurveId> other;
  for (std::size_t k = 0; k < start.curves().size() && !other; ++k)
    if (start.curves()[k].alive && !contains(first.merged_across, CurveId(k))) other = CurveId(k);
  ASSERT_TRUE(other);
  PatchLayout moved = start;
  o.prefer_merge_across = [&](const PatchLayout&, CurveId k) { return k == *other; };
  const QuadrangulateReport r = expect_quadrangulated(moved, o);
  EXPECT_TRUE(contains(r.merged_across, *other));
  EXPECT_EQ(r.pairs_merged, r.merged_across.size());
}

TEST(Quadrangulate, a_left_over_triangle_on_the_boundary_gets_a_corner_there) {
  // Given a triangle with sides on the mesh boundary beside a quad, when quadrangulated, its
  // longest boundary side gets a corner at its middle: two quads, nothing split.
  PatchLayout l = test::triangle_beside_quad(8);
  expect_counts(expect_quadrangulated(l), {.to_boundary = 1, .quads_after = 2});
}

TEST(Quadrangulate, a_left_over_triangle_inside_walks_through_a_quad_to_the_boundary) {
  // Given a triangle whose sides are all inside, with quads around it reaching the boundary, when
  // quadrangulated, the quad beside it is split by a diagonal, one half merged with it and the
  // other given a corner on the boundary: five quads; without walking, it is split into three and
  // its strips cross the quads to the boundary.
  const auto [r, s] = with_and_without_walks(test::triangle_inside_quads(12));
  expect_counts(r, {.to_boundary = 1, .quads_walked = 1, .quads_after = 5});
  EXPECT_EQ(s.triangles_split, 1u);
  EXPECT_GT(s.quads_after, r.quads_after);
}

TEST(Quadrangulate, a_left_over_triangle_is_split_and_its_strip_carried_through_the_quad) {
  PatchLayout l = test::triangle_beside_quad(8);
  QuadrangulateOptions o;
  o.walk_triangles = false;
  const QuadrangulateReport r = expect_quadrangulated(l, o);
  EXPECT_EQ(r.triangles_split, 1u);
  EXPECT_EQ(r.quads_split_two, 1u);
  EXPECT_EQ(r.quads_after, 5u);
}

TEST(Quadrangulate, two_left_over_triangles_are_joined_through_the_quad_between_them) {
  // Given two triangles that share no curve, with a quad between them, when quadrangulated, the
  // quad is split by a diagonal and each half merged with a triangle; without walking, both are
  // split into three and their strip halves the quad.
  const auto [r, s] = with_and_without_walks(test::triangles_either_side_of_a_quad(12));
  EXPECT_EQ(r.pairs_merged, 0u);
  expect_counts(r, {.walked = 2, .quads_walked = 1, .quads_after = 2});
  expect_counts(s, {.split = 2, .quads_after = 8});
  EXPECT_EQ(s.quads_split_two, 1u);
}

TEST(Quadrangulate, without_merging_every_triangle_is_split) {
  PatchLayout l = test::octahedron(3);
  QuadrangulateOptions o;
  o.merge = false;
  const QuadrangulateReport r = expect_quadrangulated(l, o);
  EXPECT_EQ(r.triangles_split, 8u);
  EXPECT_EQ(r.quads_after, 24u);
}

TEST(Quadrangulate, hands_back_the_cut_of_its_result) {
  for (PatchLayout l : {test::triangle_beside_quad(8), test::octahedron(3), test::four_quads()}) {
    std::optional<CutLayout> cut;
    quadrangulate(l, {}, &cut);
    ASSERT_TRUE(cut.has_value());
    test::expect_same_cut(*cut, l.cut());
    subdivide_layout(l, {}, &cut);
    ASSERT_TRUE(cut.has_value());
    test::expect_same_cut(*cut, l.cut());
  }
}

TEST(Quadrangulate, subdivision_makes_four_quads_of_each_quad) {
  PatchLayout l = test::four_quads(16);
  const QuadrangulateReport r = subdivide_layout(l);
  EXPECT_EQ(r.quads_split_four, 4u);
  EXPECT_EQ(r.quads_after, 16u);
  EXPECT_EQ(l.n_alive_patches(), 16u);
  test::expect_valid_cover(l);
  // Again, on the octahedron's quadrangulation: 4 quads -> 16 -> 64.
  PatchLayout o = test::octahedron(4);
  expect_quadrangulated(o);
  const std::size_t quads = o.n_alive_patches();
  subdivide_layout(o);
  EXPECT_EQ(o.n_alive_patches(), 4 * quads);
  test::expect_valid_cover(o);
}

TEST(Quadrangulate, a_mesh_too_coarse_for_a_centre_is_refused_unchanged) {
  // The unit square as two faces, the layout its two triangles: no vertex inside either for a centre.
  test::LayoutBuilder b(test::make_mesh(shapes::plane_grid(1, 1)));
  const SurfaceMesh& m = b.layout().base();
  CornerId c[4];
  for (int i = 0; i < 4; ++i) c[i] = b.corner(Vertex(i));
  const test::Route edge = [](const SurfaceMesh&, Vertex from, Vertex to) {
    return std::vector<SurfacePoint>{SurfacePoint::at_vertex(from), SurfacePoint::at_vertex(to)};
  };
  // Split along whichever diagonal is a mesh edge.
  const bool diag03 = [&] {
    bool found = false;
    m.for_each_outgoing(Vertex(0), [&](Halfedge h) { found |= m.to_vertex(h) == Vertex(3); });
    return found;
  }();
  if (diag03) {
    b.patch({c[0], c[1], c[3]}, edge);
    b.patch({c[0], c[3], c[2]}, edge);
  } else {
    b.patch({c[0], c[1], c[2]}, edge);
    b.patch({c[1], c[3], c[2]}, edge);
  }
  PatchLayout l = b.finish();
  ASSERT_TRUE(validate_layout(l).empty()) << test::list_violations(validate_layout(l));
  const PatchLayout before = l;
  QuadrangulateOptions o;
  o.merge = false;
  try {
    quadrangulate(l, o);
    FAIL() << "quadrangulated a layout with no room for centre corners";
  } catch (const EditRefused& e) {
    EXPECT_NE(std::string(e.what()).find("no mesh vertex inside the patch and no edge across it"), std::string::npos) << e.what();
  }
  expect_same_layout(before, l);
  // Merged instead, they are one quad.
  expect_quadrangulated(l);
}

struct Shape {
  std::string name;
  std::function<PolygonSoup()> make;
};

void PrintTo(const Shape& s, std::ostream* out) { *out << s.name; }

class QuadrangulateShapes : public ::testing::TestWithParam<Shape> {};

TEST_P(QuadrangulateShapes, automatic_layouts_become_all_quad) {
  const PolygonSoup soup = GetParam().make();
  const auto mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(soup).mesh);
  PatchLayout l = segment_layout(mesh).rough.layout;
  expect_quadrangulated(l);
  // And again with every triangle split, which always carries strips through quads.
  PatchLayout all = segment_layout(mesh).rough.layout;
  QuadrangulateOptions o;
  o.merge = false;
  expect_quadrangulated(all, o);
  // And with every route searched first, as large patches are (the embedding only as the fallback).
  PatchLayout searched = segment_layout(mesh).rough.layout;
  o.max_embedded_faces = 0;
  const QuadrangulateReport r = expect_quadrangulated(searched, o);
  const std::size_t split = r.triangles_split + r.quads_split_two + r.quads_split_four;
  if (split > 0) {
    EXPECT_LT(r.embedded_patches, split);  // the search finds room in most
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, QuadrangulateShapes,
                         ::testing::Values(Shape{"plane", [] { return shapes::plane_grid(24, 24); }},
                                           Shape{"height_field", [] { return shapes::height_field(24, 24, [](double x, double y) {
                                                   return 0.2 * std::sin(6 * x) * std::cos(5 * y);
                                                 }); }},
                                           Shape{"icosphere2", [] { return shapes::icosphere(2); }},
                                           Shape{"icosphere3", [] { return shapes::icosphere(3); }},
                                           Shape{"icosphere4", [] { return shapes::icosphere(4); }},
                                           Shape{"open_cylinder", [] { return shapes::open_cylinder(32, 16); }},
                                           Shape{"torus", [] { return shapes::torus(48, 16); }},
                                           Shape{"holed_plate2", [] { return shapes::holed_plate(2, 4); }},
                                           Shape{"holed_plate3", [] { return shapes::holed_plate(3, 4); }},
                                           Shape{"disjoint_union", [] {
                                                   return shapes::disjoint_union({shapes::icosphere(3), shapes::plane_grid(16, 16)});
                                                 }}),
                         [](const ::testing::TestParamInfo<Shape>& shape) { return shape.param.name; });

}  // namespace meshfit
