// The closest point of a mesh (closest_face.h): the grid's answer is the brute force's, for points
// on, inside, outside and far from a mesh.

#include <gtest/gtest.h>

#include <random>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/closest_face.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {

TEST(FaceGrid, finds_the_closest_face_as_trying_every_face_does) {
  const SurfaceMesh mesh = build_mesh_or_throw(shapes::torus(24, 12, 1.0, 0.3)).mesh;
  const FaceGrid grid(mesh);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-2.5, 2.5);
  for (int i = 0; i < 400; ++i) {
    const Vec3 p(coordinate(rng), coordinate(rng), i % 4 == 0 ? 40 * coordinate(rng) : 0.5 * coordinate(rng));
    const ClosestFace fast = grid.closest(p), all = grid.brute_force(p);
    ASSERT_EQ(fast.face, all.face) << i;
    EXPECT_EQ(fast.distance, all.distance);
    EXPECT_NEAR((fast.closest - p).norm(), fast.distance, 1e-12);
  }
  // A vertex of the mesh is on it.
  EXPECT_EQ(grid.closest(mesh.position(Vertex(5))).distance, 0);
  // With a limit nothing within reach gives no face.
  EXPECT_FALSE(grid.closest(Vec3(0, 0, 30), 1.0).face.valid());
}

}  // namespace
}  // namespace meshfit
