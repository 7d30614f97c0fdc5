#include "meshfit/mesh/write_mesh.h"

#include <filesystem>
#include <string>

#include "meshfit/mesh/read_mesh.h"
#include "mesh_test_util.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using test::expect_error;

struct Case {
  const char* file;
  std::optional<MeshFormat> format;  // to write; nothing: from the extension
  MeshFormat read_back;
};

TEST(WriteMesh, exact_round_trip_through_obj_off_and_ply) {
  // Given two triangles and a quad whose coordinates need full precision.
  const PolygonSoup soup = test::small_soup();
  const Case cases[] = {
      {"a.obj", std::nullopt, MeshFormat::obj},
      {"a.off", std::nullopt, MeshFormat::off},
      {"a.ply", std::nullopt, MeshFormat::ply_binary_le},
      {"b.ply", MeshFormat::ply_ascii, MeshFormat::ply_ascii},
      {"c.ply", MeshFormat::ply_binary_be, MeshFormat::ply_binary_be},
  };
  test::TempDir dir;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    // When written and read back.
    write_mesh(dir / c.file, soup, {.format = c.format});
    const PolygonSoup back = read_mesh(dir / c.file);
    // Then positions are bitwise equal and faces are the same, in the same order.
    EXPECT_EQ(back.format, c.read_back);
    test::expect_same_soup(soup, back);
    EXPECT_FALSE(back.merge_coincident_vertices);
  }
}

TEST(WriteMesh, stl_round_trip_as_float_with_fan_triangulation) {
  const PolygonSoup soup = test::small_soup();
  // The triangles STL must hold: the quad (1 5 4 3) fanned from its first vertex.
  const std::vector<std::array<int, 3>> triangles = {{0, 1, 2}, {1, 3, 2}, {1, 5, 4}, {1, 4, 3}};
  test::TempDir dir;
  for (const auto& [file, format] : {std::pair{"a.stl", MeshFormat::stl_binary}, std::pair{"b.stl", MeshFormat::stl_ascii}}) {
    SCOPED_TRACE(file);
    write_mesh(dir / file, soup, {.format = format == MeshFormat::stl_ascii ? std::optional(format) : std::nullopt});
    const PolygonSoup back = read_mesh(dir / file);
    EXPECT_EQ(back.format, format);
    EXPECT_TRUE(back.merge_coincident_vertices);
    ASSERT_EQ(back.n_faces(), triangles.size());
    ASSERT_EQ(back.n_vertices(), 3 * triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      ASSERT_EQ(back.face(t).size(), 3u);
      for (int k = 0; k < 3; ++k) {
        const Vec3& expected = soup.positions[triangles[t][k]];
        const Vec3& actual = back.positions[back.face(t)[k]];
        EXPECT_EQ(expected.cast<float>(), actual.cast<float>()) << "triangle " << t << " corner " << k;
      }
    }
  }
}

TEST(WriteMesh, binary_stl_header_does_not_start_with_solid) {
  test::TempDir dir;
  write_mesh(dir / "a.stl", test::small_soup());
  const std::string bytes = test::read_file(dir / "a.stl");
  EXPECT_FALSE(bytes.starts_with("solid"));
  EXPECT_EQ(bytes.size(), 84u + 50u * 4u);
}

TEST(WriteMesh, ply_attributes_are_written_and_skipped_on_reading) {
  const PolygonSoup soup = test::small_soup();
  MeshAttributes a;
  a.vertex_colors.assign(soup.n_vertices(), {10, 20, 30});
  a.face_colors.assign(soup.n_faces(), {200, 100, 0});
  a.face_ints.push_back({"patch", {7, -8, 9}});
  a.vertex_doubles.push_back({"curvature", {0.5, 1.0 / 3.0, 2, 3, 4, 5}});
  test::TempDir dir;
  write_mesh(dir / "ascii.ply", soup, {.format = MeshFormat::ply_ascii}, a);
  write_mesh(dir / "binary.ply", soup, {}, a);
  const std::string text = test::read_file(dir / "ascii.ply");
  for (const char* line : {"property uchar red\n", "property double curvature\n", "property int patch\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line;
  }
  // Vertex 1 carries its colour and its curvature in full precision; face 1 its colour and label.
  EXPECT_NE(text.find(" 10 20 30 0.3333333333333333\n"), std::string::npos);
  EXPECT_NE(text.find("3 1 3 2 200 100 0 -8\n"), std::string::npos);
  test::expect_same_soup(soup, read_mesh(dir / "ascii.ply"));
  test::expect_same_soup(soup, read_mesh(dir / "binary.ply"));
}

TEST(WriteMesh, bad_requests_fail_and_leave_no_file) {
  const PolygonSoup soup = test::small_soup();
  test::TempDir dir;
  expect_error<InvalidInputError>([&] { write_mesh(dir / "a.xyz", soup); }, {"a.xyz", "unknown mesh format"});
  EXPECT_FALSE(std::filesystem::exists(dir / "a.xyz"));

  // An out-of-range index: the existing file is left as it was.
  test::write_file(dir / "keep.off", "old");
  PolygonSoup bad = soup;
  bad.face_indices[4] = 99;
  expect_error<InvalidInputError>([&] { write_mesh(dir / "keep.off", bad); }, {"keep.off", "face 1", "out of range"});
  EXPECT_EQ(test::read_file(dir / "keep.off"), "old");

  MeshAttributes a;
  a.vertex_colors.assign(2, {0, 0, 0});
  expect_error<InvalidInputError>([&] { write_mesh(dir / "c.ply", soup, {}, a); }, {"c.ply", "vertex_colors"});
  EXPECT_FALSE(std::filesystem::exists(dir / "c.ply"));

  expect_error<IoError>([&] { write_mesh(dir / "no" / "such" / "dir.obj", soup); }, {"dir.obj"});
}

TEST(WriteMesh, non_finite_values_survive_text_round_trips) {
  PolygonSoup soup = test::small_soup();
  soup.positions[0] = Vec3(std::numeric_limits<double>::infinity(), -0.0, 5e-324);
  test::TempDir dir;
  for (const char* file : {"n.obj", "n.off"}) {
    write_mesh(dir / file, soup);
    const PolygonSoup back = read_mesh(dir / file);
    EXPECT_EQ(back.positions[0].x(), soup.positions[0].x()) << file;
    EXPECT_TRUE(std::signbit(back.positions[0].y())) << file;
    EXPECT_EQ(back.positions[0].z(), 5e-324) << file;
  }
}

}  // namespace
}  // namespace meshfit

namespace meshfit {

TEST(WritePolylines, obj_has_one_line_statement_per_polyline) {
  test::TempDir dir;
  const std::vector<std::vector<Vec3>> lines = {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, {Vec3(0.5, 0.25, 1e-17), Vec3(2, 2, 2)}};
  write_polylines_obj(dir / "c.obj", lines, {"curve_0", "curve_1"});
  const std::string text = test::read_file(dir / "c.obj");
  EXPECT_NE(text.find("o curve_0\n"), std::string::npos);
  EXPECT_NE(text.find("l 1 2 3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("l 4 5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("v 0.5 0.25 1e-17\n"), std::string::npos) << text;  // exact, shortest round trip
  // The reader takes the vertices and skips the line statements: a soup with 5 positions, no faces.
  const PolygonSoup soup = read_mesh(dir / "c.obj");
  EXPECT_EQ(soup.n_vertices(), 5u);
  EXPECT_EQ(soup.n_faces(), 0u);
}

}  // namespace meshfit
