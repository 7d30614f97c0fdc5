#include "meshfit/layout/plane_walk.h"

#include <gtest/gtest.h>

#include <cmath>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/layout/cut_mesh.h"

namespace meshfit {
namespace {

Vertex nearest_vertex(const SurfaceMesh& m, const Vec3& p) {
  Vertex best(0);
  for (std::size_t v = 0; v < m.n_vertices(); ++v)
    if ((m.position(Vertex(v)) - p).squaredNorm() < (m.position(best) - p).squaredNorm()) best = Vertex(v);
  return best;
}

void expect_walk_on_plane(const SurfaceMesh& m, const PlaneWalkResult& r, Vertex a, Vertex b, const Vec3& o, const Vec3& n) {
  ASSERT_TRUE(r.ok()) << r.failure;
  ASSERT_TRUE(r.points.front().is_vertex());
  EXPECT_EQ(r.points.front().vertex, a);
  ASSERT_TRUE(r.points.back().is_vertex());
  EXPECT_EQ(r.points.back().vertex, b);
  for (const SurfacePoint& p : r.points) EXPECT_NEAR((p.position(m) - o).dot(n), 0.0, 1e-12);
}

}  // namespace

TEST(PlaneWalk, straight_line_on_a_flat_grid) {
  const SurfaceMesh m = build_mesh_or_throw(shapes::plane_grid(8, 8)).mesh;
  const Vertex a = nearest_vertex(m, Vec3(0, 0, 0)), b = nearest_vertex(m, Vec3(1, 0.5, 0));
  const auto plane = plane_through(m.position(a), m.position(b), m.position(a) + Vec3::UnitZ());
  ASSERT_TRUE(plane);
  const PlaneWalkResult r = walk_plane(m, a, b, plane->first, plane->second);
  expect_walk_on_plane(m, r, a, b, plane->first, plane->second);
  // The points run monotonically from a to b.
  for (std::size_t i = 0; i + 1 < r.points.size(); ++i) EXPECT_LE(r.points[i].position(m).x(), r.points[i + 1].position(m).x() + 1e-15);
}

TEST(PlaneWalk, great_circle_on_a_sphere_and_cut_along_it) {
  const SurfaceMesh m = build_mesh_or_throw(shapes::icosphere(3)).mesh;
  const Vertex a = nearest_vertex(m, Vec3(1, 0.1, 0.2).normalized()), b = nearest_vertex(m, Vec3(-0.2, 1, 0.3).normalized());
  const auto plane = plane_through(m.position(a), m.position(b), Vec3::Zero());
  ASSERT_TRUE(plane);
  const PlaneWalkResult r = walk_plane(m, a, b, plane->first, plane->second);
  expect_walk_on_plane(m, r, a, b, plane->first, plane->second);
  // The shorter arc is taken: every point is closer to a or b than the far side of the sphere.
  const Vec3 mid = (m.position(a) + m.position(b)).normalized();
  for (const SurfacePoint& p : r.points) EXPECT_GT(p.position(m).dot(mid), 0.0);
  // The walk is a valid cut.
  const std::vector<std::vector<SurfacePoint>> curves = {r.points};
  const CutResult cut = cut_mesh(m, curves);
  EXPECT_GE(cut.curves[0].size(), 2u);
}

TEST(PlaneWalk, refuses_to_leave_the_allowed_faces) {
  const SurfaceMesh m = build_mesh_or_throw(shapes::plane_grid(8, 8)).mesh;
  const Vertex a = nearest_vertex(m, Vec3(0, 0.5, 0)), b = nearest_vertex(m, Vec3(1, 0.5, 0));
  const auto plane = plane_through(m.position(a), m.position(b), m.position(a) + Vec3(0.1, 0.3, 1));
  ASSERT_TRUE(plane);
  PlaneWalkOptions o;
  o.allowed = [&](Face f) { return m.centroid(f).x() < 0.6; };
  const PlaneWalkResult r = walk_plane(m, a, b, plane->first, plane->second, o);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.failure.find("allowed"), std::string::npos);
}

TEST(PlaneWalk, degenerate_plane_is_reported) {
  EXPECT_FALSE(plane_through(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)));
}

}  // namespace meshfit
