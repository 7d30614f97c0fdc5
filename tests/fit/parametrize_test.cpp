#include <gtest/gtest.h>

#include <cmath>

#include "fit_test_meshes.h"
#include "meshfit/core/error.h"
#include "meshfit/fit/parametrize.h"

namespace meshfit {
namespace {

// The parameters of a grid patch are its own (x, y) rescaled to the unit square.
void expect_grid_parameters(const PatchParametrization& pp, const SurfaceMesh& mesh, double x0, double y0, double w,
                            double tol) {
  ASSERT_EQ(pp.uv.size(), pp.disk.vertices.size());
  for (std::size_t i = 0; i < pp.uv.size(); ++i) {
    const Vec3& x = mesh.position(pp.disk.vertices[i]);
    EXPECT_NEAR(pp.uv[i].x(), (x.x() - x0) / w, tol) << "vertex " << i;
    EXPECT_NEAR(pp.uv[i].y(), (x.y() - y0) / w, tol) << "vertex " << i;
  }
}

TEST(Parametrize, harmonic_of_a_regular_grid_patch_is_the_grid) {
  // Given a flat 16x16 grid split into 2x2 patches
  const auto net = test::grid_network(16, 16, 2, 2);
  for (std::size_t p = 0; p < 4; ++p) {
    // When each patch is parametrized by mean-value weights
    const auto pp = parametrize_patch(net.mesh, net.input, p, {.method = Parametrization::harmonic});
    // Then the parameters are the grid (mean-value coordinates reproduce linear functions)
    EXPECT_EQ(pp.flipped_faces, 0u);
    expect_grid_parameters(pp, net.mesh, 0.5 * static_cast<double>(p % 2), 0.5 * static_cast<double>(p / 2), 0.5, 1e-12);
  }
}

TEST(Parametrize, coons_of_a_flat_grid_patch_is_the_grid) {
  const auto net = test::grid_network(12, 12, 2, 2);
  for (std::size_t p = 0; p < 4; ++p) {
    const auto pp = parametrize_patch(net.mesh, net.input, p, {.method = Parametrization::coons});
    EXPECT_EQ(pp.flipped_faces, 0u);
    expect_grid_parameters(pp, net.mesh, 0.5 * static_cast<double>(p % 2), 0.5 * static_cast<double>(p / 2), 0.5, 1e-10);
  }
}

TEST(Parametrize, boundary_follows_each_curve_by_arc_length_in_the_curve_direction) {
  // A curved height field: the boundary parameters are arc length, not x.
  const auto net = test::grid_network(12, 12, 2, 2, [](double x, double y) { return 0.4 * std::sin(3 * x) * y; });
  for (std::size_t p = 0; p < net.input.n_patches(); ++p) {
    const auto pp = parametrize_patch(net.mesh, net.input, p);
    for (int k = 0; k < 4; ++k) {
      const PatchSide& s = net.input.patch_sides[p][static_cast<std::size_t>(k)];
      const auto& chain = net.input.curve_vertices[s.curve.index()];
      const auto t = arc_length_parameters(net.mesh, chain);
      for (std::size_t c = 0; c < chain.size(); ++c) {
        std::size_t i = 0;
        while (pp.disk.vertices[i] != chain[c]) ++i;
        const Vec2 expected = side_to_square(k, s.forward ? t[c] : 1.0 - t[c]);
        // Corners exactly; other points to rounding of 1 - t.
        EXPECT_NEAR((pp.uv[i] - expected).norm(), 0.0, 1e-15);
      }
    }
  }
}

TEST(Parametrize, both_methods_are_one_to_one_on_gentle_patches) {
  const auto net = test::cube_network(8, true);
  for (const auto method : {Parametrization::coons, Parametrization::harmonic})
    for (std::size_t p = 0; p < net.input.n_patches(); ++p) {
      const auto pp = parametrize_patch(net.mesh, net.input, p, {.method = method});
      EXPECT_EQ(pp.flipped_faces, 0u) << parametrization_name(method) << " patch " << p;
      for (const Vec2& uv : pp.uv) {
        EXPECT_GE(uv.minCoeff(), 0.0);
        EXPECT_LE(uv.maxCoeff(), 1.0);
      }
    }
}

TEST(Parametrize, harmonic_stays_one_to_one_where_coons_folds) {
  // Given 5/6 of a sphere as one patch bounded by a small loop: the Coons patch of that loop is
  // nearly flat and the whole cap projects onto it from both sides
  const auto net = test::open_box_patch(8);
  const auto coons = parametrize_patch(net.mesh, net.input, 0, {.method = Parametrization::coons});
  const auto harmonic = parametrize_patch(net.mesh, net.input, 0, {.method = Parametrization::harmonic});
  // Then the fold is detected and reported, and the mean-value map has none
  EXPECT_GT(coons.flipped_faces, 0u);
  EXPECT_EQ(harmonic.flipped_faces, 0u);
  EXPECT_EQ(count_flipped_faces(net.mesh, harmonic.disk, harmonic.uv), 0u);
}

TEST(Parametrize, a_boundary_face_on_one_side_is_degenerate_not_folded) {
  // Given a disk whose boundary runs 0, 1, 2 along one side of the square (face 0-1-2 is a segment
  // in (u,v) by construction) with interior vertex 3
  const SurfaceMesh mesh = SurfaceMesh::from_triangles({Vec3(0, 0, 0), Vec3(0.5, 0.1, 0), Vec3(1, 0, 0), Vec3(0.5, 0.5, 0)},
                                                       {{0, 1, 2}, {0, 2, 3}});
  PatchDisk disk;
  disk.faces = {Face(0), Face(1)};
  disk.vertices = {Vertex(0), Vertex(1), Vertex(2), Vertex(3)};
  disk.n_boundary = 3;
  std::vector<Vec2> uv{Vec2(0, 0), Vec2(0.5, 0), Vec2(1, 0), Vec2(0.5, 0.5)};
  // Then the segment is not a fold
  EXPECT_EQ(count_flipped_faces(mesh, disk, uv), 0u);
  // But the same boundary face reversed is, and so is a zero-area face with an interior vertex
  uv[1] = Vec2(0.5, 0.1);
  EXPECT_EQ(count_flipped_faces(mesh, disk, uv), 1u);
  uv[1] = Vec2(0.5, 0);
  uv[3] = Vec2(0.7, 0);
  EXPECT_EQ(count_flipped_faces(mesh, disk, uv), 1u);
}

TEST(Parametrize, patch_disk_lists_each_interior_vertex_once_and_refuses_one_touching_another_patch) {
  // Given an 8 x 8 grid as one patch
  auto net = test::grid_network(8, 8, 1, 1);
  const PatchDisk disk = patch_disk(net.mesh, net.input, 0);
  // Then its 7 x 7 interior vertices follow the 32 boundary ones, each once, ascending
  ASSERT_EQ(disk.n_boundary, 32u);
  ASSERT_EQ(disk.vertices.size(), 32u + 49u);
  for (std::size_t i = disk.n_boundary + 1; i < disk.vertices.size(); ++i) EXPECT_LT(disk.vertices[i - 1], disk.vertices[i]);
  // When a face at an interior vertex belongs to another patch: the vertex's first face (from its
  // first outgoing halfedge) or another of its faces
  const Vertex v = disk.vertices[disk.n_boundary + 24];
  const Face home = net.mesh.face(net.mesh.vertex_halfedge(v));
  Face other = home;
  net.mesh.for_each_outgoing(v, [&](Halfedge h) {
    if (net.mesh.face(h) != home) other = net.mesh.face(h);
  });
  for (const Face f : {home, other}) {
    FitInput input = net.input;
    input.face_patch[f.index()] = PatchId(1);
    // Then the disk is refused
    EXPECT_THROW(patch_disk(net.mesh, input, 0), TopologyError);
  }
}

TEST(Parametrize, harmonic_of_a_large_patch_is_solved_accurately) {
  // Given a flat 120 x 120 grid as one patch: 14,161 interior unknowns, solved by the
  // multigrid-preconditioned iteration rather than directly
  const auto net = test::grid_network(120, 120, 1, 1);
  const auto pp = parametrize_patch(net.mesh, net.input, 0, {.method = Parametrization::harmonic});
  // Then the parameters are the grid to within the solve's tolerance (a relative residual of 1e-5
  // from the nested start leaves smooth errors of up to 9.1e-5), with no fold
  EXPECT_EQ(pp.flipped_faces, 0u);
  expect_grid_parameters(pp, net.mesh, 0, 0, 1, 2e-4);
}

}  // namespace
}  // namespace meshfit
