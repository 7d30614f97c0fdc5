// Reading corner points and snapping them to the mesh.

#include "meshfit/segmentation/corners.h"

#include <random>

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

TEST(CornerPoints, text_lines_with_comments) {
  const auto p = parse_corner_points("# corners\n1 2 3\n\n  -0.5 0 1e-3  # tip\n", "c.txt");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].position, Vec3(1, 2, 3));
  EXPECT_EQ(p[1].position, Vec3(-0.5, 0, 1e-3));
  EXPECT_EQ(p[1].where, "c.txt line 4");
}

TEST(CornerPoints, json_object_and_bare_array) {
  const auto a = parse_corner_points(R"({"corners": [[0, 0, 1], [1, 0, 0]]})", "c.json");
  const auto b = parse_corner_points("[[0, 0, 1], [1, 0, 0]]", "c.json");
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(a[1].position, Vec3(1, 0, 0));
  EXPECT_EQ(b[0].position, Vec3(0, 0, 1));
}

TEST(CornerPoints, malformed_input_names_the_line_or_corner) {
  try {
    parse_corner_points("1 2 3\n1 2\n", "c.txt");
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.txt line 2"), std::string::npos) << e.what();
  }
  try {
    parse_corner_points(R"({"corners": [[0, 0, 1], [1, "x", 0]]})", "c.json");
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("corner 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_corner_points("1 2 3 4\n", "c.txt"), InvalidInputError);
  EXPECT_THROW(parse_corner_points("{\"corners\": 3}", "c.json"), InvalidInputError);
  EXPECT_THROW(parse_corner_points("[[1,2,3]", "c.json"), InvalidInputError);
  EXPECT_THROW(read_corner_points("/nonexistent/corners.txt"), IoError);
}

TEST(SnapCorners, points_on_faces_snap_to_those_faces) {
  const SurfaceMesh mesh = build_mesh_or_throw(shapes::icosphere(3)).mesh;
  std::vector<CornerPoint> points;
  for (std::size_t f = 0; f < mesh.n_faces(); f += 37) points.push_back({mesh.centroid(Face(f)), std::to_string(f)});
  const auto s = snap_corners(mesh, points);
  ASSERT_EQ(s.size(), points.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s[i].face, Face(37 * i));
    EXPECT_LT(s[i].distance, 1e-12);
  }
}

TEST(SnapCorners, grid_search_matches_brute_force) {
  // Given points near (within the tolerance of) a torus, and some exactly on vertices
  const SurfaceMesh mesh = build_mesh_or_throw(shapes::torus(64, 24)).mesh;
  std::mt19937_64 rng(3);
  std::vector<CornerPoint> points;
  for (int i = 0; i < 300; ++i) {
    const Face f(static_cast<std::int32_t>(rng() % mesh.n_faces()));
    const Vec3 n = mesh.face_normal(f);
    const double off = (static_cast<double>(rng() % 1000) / 1000.0 - 0.5) * 1e-3;
    points.push_back({mesh.centroid(f) + off * n, "p"});
  }
  SnapOptions o;
  o.tolerance = 1e-3;
  const auto s = snap_corners(mesh, points, o);
  for (std::size_t i = 0; i < points.size(); ++i) {
    double best = 1e300;
    for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
      const auto v = mesh.vertices(Face(f));
      best = std::min(best, (closest_point_on_triangle(points[i].position, mesh.position(v[0]), mesh.position(v[1]), mesh.position(v[2])) -
                             points[i].position).norm());
    }
    EXPECT_DOUBLE_EQ(s[i].distance, best) << i;
  }
}

TEST(SnapCorners, a_point_off_the_mesh_is_named_with_its_distance) {
  const SurfaceMesh mesh = build_mesh_or_throw(shapes::icosphere(2)).mesh;
  const std::vector<CornerPoint> points{{Vec3(1, 0, 0), "c.txt line 1"}, {Vec3(0, 0, 3), "c.txt line 2"}};
  try {
    snap_corners(mesh, points);
    FAIL();
  } catch (const InvalidInputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("c.txt line 2"), std::string::npos) << what;
    EXPECT_NE(what.find("(0, 0, 3)"), std::string::npos) << what;
    EXPECT_NE(what.find(" 2 from the mesh"), std::string::npos) << what;  // unit sphere: distance 2
  }
}

TEST(SnapCorners, a_point_too_far_to_square_is_named_with_a_finite_distance) {
  const SurfaceMesh mesh = build_mesh_or_throw(shapes::icosphere(2)).mesh;
  const std::vector<CornerPoint> points{{Vec3(0, 0, 1e300), "c.txt line 1"}};
  try {
    snap_corners(mesh, points);
    FAIL();
  } catch (const InvalidInputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("c.txt line 1"), std::string::npos) << what;
    EXPECT_NE(what.find("outside its bounding box"), std::string::npos) << what;
    EXPECT_EQ(what.find("inf"), std::string::npos) << what;
    EXPECT_EQ(what.find("-1"), std::string::npos) << what;
  }
}

TEST(ClosestPointOnTriangle, regions) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closest_point_on_triangle(Vec3(0.2, 0.2, 5), a, b, c).isApprox(Vec3(0.2, 0.2, 0)));
  EXPECT_EQ(closest_point_on_triangle(Vec3(-1, -1, 0), a, b, c), a);
  EXPECT_EQ(closest_point_on_triangle(Vec3(2, -1, 0), a, b, c), b);
  EXPECT_TRUE(closest_point_on_triangle(Vec3(0.5, -1, 1), a, b, c).isApprox(Vec3(0.5, 0, 0)));
  EXPECT_TRUE(closest_point_on_triangle(Vec3(1, 1, 0), a, b, c).isApprox(Vec3(0.5, 0.5, 0)));
}

}  // namespace
}  // namespace meshfit
