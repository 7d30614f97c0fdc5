#include "meshfit/export/build_brep.h"

#include <gtest/gtest.h>

#include "export_check.h"
#include "meshfit/core/error.h"

namespace meshfit {
namespace {

using test::cube_network;
using test::fit_test_network;
using test::grid_network;

struct Expected {
  std::size_t faces, shells, closed_shells, solids, free_edges, free_edge_loops;
};

void expect_summary(const ShapeSummary& s, const Expected& e) {
  EXPECT_TRUE(s.valid) << s.check_message;
  EXPECT_EQ(s.faces, e.faces);
  EXPECT_EQ(s.shells, e.shells);
  EXPECT_EQ(s.closed_shells, e.closed_shells);
  EXPECT_EQ(s.solids, e.solids);
  EXPECT_EQ(s.free_edges, e.free_edges);
  EXPECT_EQ(s.free_edge_loops, e.free_edge_loops);
  EXPECT_EQ(s.open_free_edge_chains, 0u);
  if (s.solids > 0) {
    EXPECT_GT(s.volume, 0.0) << "a solid is inside out";
  }
}

TEST(BuildBrep, closed_network_is_one_valid_solid_without_free_edges) {
  // Given the 6 quads of a cubed sphere, fitted
  const auto fitted = fit_test_network(cube_network(6, true));
  // When its B-rep is built
  const ShapeSummary s = summarize_shape(build_brep(fitted.network, fitted.input.patch_sides));
  // Then every patch is a face of one closed shell, the boundary of one solid enclosing what the mesh encloses
  expect_summary(s, {.faces = 6, .shells = 1, .closed_shells = 1, .solids = 1, .free_edges = 0, .free_edge_loops = 0});
  double mesh_volume = 0;
  for (const auto& t : fitted.mesh.triangles()) {
    const auto x = fitted.mesh.positions();
    mesh_volume += x[static_cast<std::size_t>(t[0])].dot(x[static_cast<std::size_t>(t[1])].cross(x[static_cast<std::size_t>(t[2])])) / 6.0;
  }
  EXPECT_NEAR(s.volume, mesh_volume, 0.01 * mesh_volume);
}

TEST(BuildBrep, volume_is_the_exact_integral_over_the_faces) {
  // Given the fitted cubed sphere (curved bicubic faces) and the fitted cube (flat faces)
  const auto sphere = fit_test_network(cube_network(6, true));
  const BrepShape shape = build_brep(sphere.network, sphere.input.patch_sides);
  // Then the summary's volume is BRepGProp's adaptive integration to 1e-11 within round-off, not
  // only its fixed rule (a few 1e-6 off on such faces)
  const double volume = summarize_shape(shape).volume;
  EXPECT_NEAR(volume, general_solid_volume(shape, 1e-11), 1e-10 * volume);
  EXPECT_NEAR(volume, general_solid_volume(shape), 1e-4 * volume);
  const auto cube = fit_test_network(cube_network(4, false));
  EXPECT_NEAR(summarize_shape(build_brep(cube.network, cube.input.patch_sides)).volume, 8.0, 1e-12);
}

TEST(BuildBrep, open_network_is_a_shell_bounded_by_the_mesh_boundary) {
  const auto fitted = fit_test_network(grid_network(12, 9, 4, 3, [](double x, double y) { return 0.2 * x * x - 0.1 * x * y; }));
  const ShapeSummary s = summarize_shape(build_brep(fitted.network, fitted.input.patch_sides));
  // The boundary of a 4 by 3 grid of patches: 2 * (4 + 3) curves, one closed loop.
  expect_summary(s, {.faces = 12, .shells = 1, .closed_shells = 0, .solids = 0, .free_edges = 14, .free_edge_loops = 1});
}

TEST(BuildBrep, each_closed_component_is_its_own_solid) {
  const auto a = cube_network(4, true);
  const auto b = cube_network(5, true, 0.5);
  const auto fitted = fit_test_network(test::disjoint_union(a, b, Vec3(3, 0, 0)));
  const ShapeSummary s = summarize_shape(build_brep(fitted.network, fitted.input.patch_sides));
  expect_summary(s, {.faces = 12, .shells = 2, .closed_shells = 2, .solids = 2, .free_edges = 0, .free_edge_loops = 0});
}

TEST(BuildBrep, inward_normals_still_give_a_solid_that_is_not_inside_out) {
  // Given the cubed sphere with every patch's orientation flipped (u and v swapped, sides reversed)
  auto fitted = fit_test_network(cube_network(4, true));
  for (std::size_t p = 0; p < fitted.network.patches.size(); ++p) {
    const BSplineSurface& s = fitted.network.patches[p];
    std::vector<Vec3> swapped;
    for (int j = 0; j < s.n_v(); ++j)
      for (int i = 0; i < s.n_u(); ++i) swapped.push_back(s.control_point(i, j));
    fitted.network.patches[p] = BSplineSurface(s.degree_v(), s.degree_u(), s.knots_v(), s.knots_u(), swapped);
    auto& sides = fitted.input.patch_sides[p];
    // Swapping u and v maps side k onto side 3 - k, walked the other way.
    sides = {sides[3], sides[2], sides[1], sides[0]};
    for (PatchSide& side : sides) side.forward = !side.forward;
  }
  const BrepShape shape = build_brep(fitted.network, fitted.input.patch_sides);
  const ShapeSummary s = summarize_shape(shape);
  expect_summary(s, {.faces = 6, .shells = 1, .closed_shells = 1, .solids = 1, .free_edges = 0, .free_edge_loops = 0});
  // The reversed faces' integrals count with their sign: the same volume as the general integration
  EXPECT_NEAR(s.volume, general_solid_volume(shape, 1e-11), 1e-10 * s.volume);
}

TEST(BuildBrep, refuses_sides_that_do_not_match_the_network) {
  const auto fitted = fit_test_network(grid_network(4, 4, 2, 2));
  PatchSides sides = fitted.input.patch_sides;
  sides.pop_back();
  EXPECT_THROW(build_brep(fitted.network, sides), InvalidInputError);
  sides = fitted.input.patch_sides;
  sides[0][1].curve = CurveId(static_cast<std::int32_t>(fitted.network.map.curve.size()));
  EXPECT_THROW(build_brep(fitted.network, sides), InvalidInputError);
}

TEST(BuildBrep, inconsistently_oriented_patches_fail_the_check) {
  // Given a patch whose sides run the other way round (its wire against its surface's normal)
  const auto fitted = fit_test_network(grid_network(4, 4, 2, 1));
  PatchSides sides = fitted.input.patch_sides;
  std::swap(sides[1][1], sides[1][3]);
  std::swap(sides[1][0], sides[1][2]);
  // Then the shape is built but BRepCheck says why it is invalid
  const ShapeSummary s = summarize_shape(build_brep(fitted.network, sides));
  EXPECT_FALSE(s.valid);
  EXPECT_FALSE(s.check_message.empty());
}

}  // namespace
}  // namespace meshfit
