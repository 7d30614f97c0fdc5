#include <string>

#include "meshfit/mesh/read_mesh.h"
#include "mesh_test_util.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using test::expect_error;

PolygonSoup read_obj_text(std::string_view text) { return read_mesh_buffer(text, MeshFormat::obj, "t.obj"); }

TEST(ReadObj, all_index_forms_give_the_same_faces) {
  // Given one quad written with each index form OBJ allows.
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\n";
  for (const char* face : {"f 1 2 3 4", "f 1/1 2/1 3/1 4/1", "f 1/1/1 2/1/1 3/1/1 4/1/1", "f 1//1 2//1 3//1 4//1",
                           "f -4 -3 -2 -1", "f -4/-1 -3/-1 -2/-1 -1/-1"}) {
    // When read.
    const PolygonSoup soup = read_obj_text(vertices + face + "\n");
    // Then the face is the 0-based quad on line 7.
    ASSERT_EQ(soup.n_faces(), 1u) << face;
    const auto f = soup.face(0);
    EXPECT_EQ(std::vector<std::int64_t>(f.begin(), f.end()), (std::vector<std::int64_t>{0, 1, 2, 3})) << face;
    EXPECT_EQ(soup.face_lines[0], 7u);
    EXPECT_EQ(soup.positions[3], Vec3(0, 1, 0));
  }
}

TEST(ReadObj, relative_indices_refer_to_vertices_read_so_far) {
  const PolygonSoup soup = read_obj_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -3 -2 -1\n");
  ASSERT_EQ(soup.n_faces(), 2u);
  EXPECT_EQ(soup.face(1)[0], 1);
  EXPECT_EQ(soup.face(1)[2], 3);
}

TEST(ReadObj, comments_groups_and_continuations) {
  const PolygonSoup soup = read_obj_text(
      "# a comment\r\nmtllib a.mtl\r\no thing\r\ng group\r\ns off\r\nusemtl red\r\n"
      "v 0 0 0 # trailing comment\r\nv 1 \\\r\n 0 0\r\nv 0 1 0\r\nl 1 2\r\np 1\r\n\r\nf 1 2 \\\n 3\r\n");
  EXPECT_EQ(soup.n_vertices(), 3u);
  EXPECT_EQ(soup.positions[1], Vec3(1, 0, 0));
  ASSERT_EQ(soup.n_faces(), 1u);
  EXPECT_EQ(soup.face(0)[2], 2);
  EXPECT_EQ(soup.face_lines[0], 14u);
}

TEST(ReadObj, out_of_range_positive_indices_are_kept_for_the_builder) {
  const PolygonSoup soup = read_obj_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  ASSERT_EQ(soup.n_faces(), 1u);
  EXPECT_EQ(soup.face(0)[2], 8);
}

TEST(ReadObj, index_zero_is_an_error_naming_the_line) {
  test::TempDir dir;
  test::write_file(dir / "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 0 1 2\n");
  expect_error<InvalidInputError>([&] { read_mesh(dir / "zero.obj"); },
                                  {(dir / "zero.obj").string() + ":5:", "index 0", "start at 1"});
}

TEST(ReadObj, face_with_two_vertices_is_an_error_naming_the_line) {
  test::TempDir dir;
  test::write_file(dir / "two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n");
  expect_error<InvalidInputError>([&] { read_mesh(dir / "two.obj"); },
                                  {(dir / "two.obj").string() + ":4:", "2 vertices", "at least 3"});
}

TEST(ReadObj, relative_index_before_the_first_vertex_is_an_error) {
  expect_error<InvalidInputError>([] { read_obj_text("v 0 0 0\nv 1 0 0\nf -1 -2 -3\n"); },
                                  {"t.obj:3:", "relative vertex index -3", "before the first vertex"});
}

TEST(ReadObj, non_number_coordinate_is_an_error_naming_the_line) {
  test::TempDir dir;
  test::write_file(dir / "nan.obj", "v 0 0 0\nv 1 zero 0\n");
  expect_error<InvalidInputError>([&] { read_mesh(dir / "nan.obj"); },
                                  {(dir / "nan.obj").string() + ":2:", "not a number", "'zero'", "y coordinate"});
}

TEST(ReadObj, missing_coordinate_and_bad_index_are_errors) {
  expect_error<InvalidInputError>([] { read_obj_text("v 0 0\n"); }, {"t.obj:1:", "z coordinate"});
  expect_error<InvalidInputError>([] { read_obj_text("v 0 0 0\nf 1 2 x\n"); }, {"t.obj:2:", "not a vertex index", "'x'"});
  expect_error<InvalidInputError>([] { read_obj_text("v 0 0 0\nf 1 2 99999999999999999999\n"); },
                                  {"t.obj:2:", "out of range"});
}

TEST(ReadObj, unknown_statement_is_refused) {
  expect_error<InvalidInputError>([] { read_obj_text("v 0 0 0\nvertex 1 2 3\n"); },
                                  {"t.obj:2:", "unknown OBJ statement", "'vertex'"});
}

}  // namespace
}  // namespace meshfit
