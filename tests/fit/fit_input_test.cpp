// FitInput from real PatchLayouts (built by hand, cut, converted, fitted) and the input checks that
// keep each patch a disk bounded by its four sides.

#include "meshfit/fit/fit_input.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>

#include "../layout/layout_test_util.h"
#include "fit_test_meshes.h"
#include "meshfit/core/error.h"
#include "meshfit/fit/fit_patches.h"

namespace meshfit {
namespace {

struct Converted {
  CutLayout cut;
  FitInput input;
  std::vector<PatchId> origin;
};

Converted convert(const PatchLayout& layout) {
  validate_layout_or_throw(layout);
  Converted c{layout.cut(), {}, {}};
  c.input = fit_input_from_layout(layout, c.cut, &c.origin);
  validate_fit_input(c.cut.mesh, c.input);
  return c;
}

TEST(FitInputFromLayout, one_quad_on_a_height_field_with_its_four_boundary_corners) {
  // Given a height-field grid whose four boundary corners are the corners of its one patch, the
  // sides walked along vertical planes
  const int n = 24;
  auto wave = [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); };
  test::LayoutBuilder b(test::make_mesh(shapes::height_field(n, n, wave)));
  const SurfaceMesh& m = b.layout().base();
  const CornerId c00 = b.corner(test::nearest_vertex(m, {0, 0, wave(0, 0)})), c10 = b.corner(test::nearest_vertex(m, {1, 0, wave(1, 0)})),
                 c11 = b.corner(test::nearest_vertex(m, {1, 1, wave(1, 1)})), c01 = b.corner(test::nearest_vertex(m, {0, 1, wave(0, 1)}));
  b.patch({c00, c10, c11, c01}, test::plane_route([](const Vec3& a, const Vec3&) { return Vec3(a + Vec3::UnitZ()); }));
  const Converted c = convert(b.finish());
  // Then it converts to one patch covering every face, and fits as a single surface
  ASSERT_EQ(c.input.n_patches(), 1u);
  EXPECT_EQ(c.origin, std::vector<PatchId>{PatchId(0)});
  for (const PatchId p : c.input.face_patch) EXPECT_EQ(p, PatchId(0));
  const FitResult r = fit_patches(c.cut.mesh, c.input, {.control_points = 8});
  EXPECT_LT(r.report.max_relative(), 1e-3);
  EXPECT_EQ(r.report.c0_gap, 0.0);
  EXPECT_EQ(r.report.flipped_faces, 0u);
  EXPECT_EQ(r.report.n_points, c.cut.mesh.n_vertices()) << "every vertex is a fitting point, once";
}

TEST(FitInputFromLayout, four_quads_on_a_plane_are_fitted_exactly) {
  const Converted c = convert(test::four_quads(8));
  ASSERT_EQ(c.input.n_patches(), 4u);
  // The paper's C0 fit (G1's penalty weight costs digits of rounding: continuity_test).
  const FitResult r = fit_patches(c.cut.mesh, c.input, {.control_points = 5, .continuity = Continuity::c0});
  EXPECT_LT(r.report.max_distance, 1e-12);
  EXPECT_EQ(r.report.c0_gap, 0.0);
  ASSERT_EQ(r.network.patches.size(), 4u);
}

//! The cube's 6 faces as corner cycles, counter-clockwise seen from outside; corner k is at
//! ((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1) / sqrt(3).
constexpr std::array<std::array<int, 4>, 6> cube_cycles{{
    {1, 3, 7, 5},  // +x
    {0, 4, 6, 2},  // -x
    {2, 6, 7, 3},  // +y
    {0, 1, 5, 4},  // -y
    {4, 5, 7, 6},  // +z
    {0, 2, 3, 1},  // -z
}};

TEST(FitInputFromLayout, cubed_sphere_on_an_icosphere) {
  // Given an icosphere split into 6 quads by great-circle arcs between its vertices nearest the
  // cube's corners (the arcs cross the mesh's edges: the cut mesh gets new vertices)
  test::LayoutBuilder b(test::make_mesh(shapes::icosphere(4)));
  const SurfaceMesh& m = b.layout().base();
  std::array<CornerId, 8> corner;
  for (int k = 0; k < 8; ++k)
    corner[static_cast<std::size_t>(k)] =
        b.corner(test::nearest_vertex(m, Vec3((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1).normalized()));
  const test::Route great_circle = test::plane_route([](const Vec3&, const Vec3&) { return Vec3::Zero(); });
  for (const auto& cycle : cube_cycles) {
    std::vector<CornerId> cs;
    for (const int k : cycle) cs.push_back(corner[static_cast<std::size_t>(k)]);
    b.patch(cs, great_circle);
  }
  const Converted c = convert(b.finish());
  ASSERT_EQ(c.input.n_patches(), 6u);
  EXPECT_GT(c.cut.mesh.n_vertices(), m.n_vertices()) << "the arcs were expected to cross edges";
  // When fitted
  const FitResult r = fit_patches(c.cut.mesh, c.input, {.control_points = 7});
  // Then the network is closed and exact at its seams, and close to the mesh
  EXPECT_EQ(r.report.c0_gap, 0.0);
  EXPECT_EQ(r.report.flipped_faces, 0u);
  EXPECT_LT(r.report.max_relative(), 2e-3);
  std::size_t shared = 0;
  for (const auto& ids : r.network.map.curve) shared += ids.empty() ? 0 : 1;
  EXPECT_EQ(shared, 12u);
  // The surfaces, not only their data points, stay on the sphere (the icosphere's chords are ~1e-3 inside).
  for (const BSplineSurface& s : r.network.patches)
    for (int i = 0; i <= 10; ++i)
      for (int j = 0; j <= 10; ++j) EXPECT_LT(std::abs(s.evaluate(i / 10.0, j / 10.0).norm() - 1.0), 5e-3);
}

TEST(FitInputFromLayout, triangle_patches_are_refused) {
  // A plane grid split by its diagonal into two triangles.
  const int n = 6;
  test::LayoutBuilder b(test::make_mesh(shapes::plane_grid(n, n)));
  const CornerId a = b.corner(test::grid_vertex(n, 0, 0)), c = b.corner(test::grid_vertex(n, n, 0)),
                 d = b.corner(test::grid_vertex(n, n, n)), e = b.corner(test::grid_vertex(n, 0, n));
  b.patch({a, c, d}, test::grid_route(n));
  b.patch({a, d, e}, test::grid_route(n));
  const PatchLayout layout = b.finish();
  EXPECT_THROW(fit_input_from_layout(layout, layout.cut()), InvalidInputError);
}

TEST(FitInput, a_patch_with_one_curve_on_two_sides_is_refused) {
  // Given a grid patch whose right and left sides are made the same curve (a seam), as a patch
  // closing up into a cylinder would have
  auto net = test::grid_network(6, 6, 1, 1);
  FitInput seam = net.input;
  seam.patch_sides[0][3] = {seam.patch_sides[0][1].curve, false};
  // Then the input is refused, naming the patch: the patch is not a disk on the mesh
  try {
    validate_fit_input(net.mesh, seam);
    ADD_FAILURE() << "no error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("patch 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_patches(net.mesh, seam), InvalidInputError);
}

TEST(FitInput, a_boundary_passing_a_vertex_twice_is_refused) {
  // Given a patch whose side 0 detours through a vertex of side 1 and back
  auto net = test::grid_network(4, 4, 1, 1);
  FitInput pinched = net.input;
  auto& bottom = pinched.curve_vertices[pinched.patch_sides[0][0].curve.index()];
  const Vertex last = bottom.back();  // the corner (4, 0); (4, 1) is on side 1
  bottom.push_back(Vertex(last.value() + 5));
  bottom.push_back(last);
  EXPECT_THROW(validate_fit_input(net.mesh, pinched), InvalidInputError);
}

TEST(FitInput, side_chains_shared_in_either_direction_become_one_curve) {
  const auto net = test::grid_network(8, 4, 2, 1);
  ASSERT_EQ(net.input.n_patches(), 2u);
  EXPECT_EQ(net.input.n_curves(), 7u);  // 4 + 4 sides, one shared
  EXPECT_EQ(net.input.patch_sides[0][1].curve, net.input.patch_sides[1][3].curve);
  EXPECT_NE(net.input.patch_sides[0][1].forward, net.input.patch_sides[1][3].forward);
  // A third side on the same curve is refused.
  std::vector<std::array<std::vector<Vertex>, 4>> chains(3);
  for (std::size_t p = 0; p < 2; ++p)
    for (int k = 0; k < 4; ++k) chains[p][static_cast<std::size_t>(k)] = side_vertices(net.input, p, k);
  chains[2] = chains[0];
  EXPECT_THROW(fit_input_from_side_chains(std::vector<PatchId>(net.input.face_patch.size(), PatchId(0)), chains), InvalidInputError);
}

}  // namespace
}  // namespace meshfit
