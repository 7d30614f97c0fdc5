#include <string>

#include "meshfit/mesh/read_mesh.h"
#include "mesh_test_util.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using test::expect_error;

PolygonSoup read_off_text(std::string_view text) { return read_mesh_buffer(text, MeshFormat::off, "t.off"); }

TEST(ReadOff, header_variants_comments_and_colours) {
  // Given the same two faces under several header styles, with comments, blank lines and colours.
  const char* texts[] = {
      "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
      "OFF 4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3",
      "# c\n\nOFF\n# counts\n4 2\n\n0 0 0 # v0\n1 0 0\n\n1 1 0\n0 1 0\n# faces\n3 0 1 2\n3 0 2 3\n# end\n",
      "COFF\r\n4 2 0\r\n0 0 0 255 0 0 255\r\n1 0 0 0.9 0 0\r\n1 1 0 1 1 1 1\r\n0 1 0 0 0 0 0\r\n3 0 1 2 255 0 0\r\n"
      "3 0 2 3 0.1 0.2 0.3\r\n",
      "NOFF\n4 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n3  0 1 2\n3  0 2 3\n",
      "STOFF\n4 2 0\n0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n3 0 1 2\n3 0 2 3\n",
  };
  for (const char* text : texts) {
    // When read, then the faces and positions are the same.
    const PolygonSoup soup = read_off_text(text);
    ASSERT_EQ(soup.n_vertices(), 4u) << text;
    ASSERT_EQ(soup.n_faces(), 2u) << text;
    EXPECT_EQ(soup.positions[2], Vec3(1, 1, 0)) << text;
    EXPECT_EQ(soup.face(1)[2], 3) << text;
    EXPECT_GT(soup.face_lines[1], soup.face_lines[0]);
  }
}

TEST(ReadOff, header_claiming_a_trillion_vertices_is_refused_before_allocating) {
  // Given a 40-byte file whose header claims 10^12 vertices.
  test::TempDir dir;
  test::write_file(dir / "huge.off", "OFF\n1000000000000 1 0\n0 0 0\n3 0 0 0\n");
  // Then reading fails at once, naming the claim and the real size (and nothing huge is reserved).
  expect_error<InvalidInputError>([&] { read_mesh(dir / "huge.off"); },
                                  {(dir / "huge.off").string() + ":2:", "header claims 1000000000000 vertices",
                                   "has only", "bytes"});
  expect_error<InvalidInputError>([] { read_off_text("OFF\n3 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"); },
                                  {"t.off:2:", "1000000000000 faces"});
}

TEST(ReadOff, truncated_vertices_say_how_many_were_expected) {
  test::TempDir dir;
  test::write_file(dir / "cut.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n0 1 0\n");
  expect_error<InvalidInputError>([&] { read_mesh(dir / "cut.off"); },
                                  {(dir / "cut.off").string() + ":", "truncated", "expected 5 vertices",
                                   "ends after 3"});
}

TEST(ReadOff, truncated_faces_say_how_many_were_expected) {
  std::string text = "OFF\n3 4 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n";
  expect_error<InvalidInputError>([&] { read_off_text(text); }, {"t.off:", "expected 4 faces", "ends after 2"});
  // A face cut in the middle of its line.
  text += "3 0 1";
  expect_error<InvalidInputError>([&] { read_off_text(text); }, {"t.off:8:", "face 2", "claims 3 vertices"});
}

TEST(ReadOff, non_number_is_an_error_naming_the_line) {
  test::TempDir dir;
  test::write_file(dir / "nan.off", "OFF\n3 1 0\n0 0 0\n1 abc 0\n0 1 0\n3 0 1 2\n");
  expect_error<InvalidInputError>([&] { read_mesh(dir / "nan.off"); },
                                  {(dir / "nan.off").string() + ":4:", "not a number", "'abc'", "vertex 1"});
  expect_error<InvalidInputError>([] { read_off_text("OFF\nthree 1 0\n"); }, {"t.off:2:", "not a number", "vertex count"});
  expect_error<InvalidInputError>([] { read_off_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 one 2\n"); },
                                  {"t.off:6:", "not a number", "'one'"});
}

TEST(ReadOff, face_vertex_count_must_be_at_least_three_and_bounded) {
  expect_error<InvalidInputError>([] { read_off_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"); },
                                  {"t.off:6:", "face 0 has 2 vertices", "at least 3"});
  expect_error<InvalidInputError>([] { read_off_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n"); },
                                  {"t.off:6:", "claims 4000000000 vertices", "bytes are left"});
}

TEST(ReadOff, negative_indices_are_kept_for_the_builder) {
  const PolygonSoup soup = read_off_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n");
  EXPECT_EQ(soup.face(0)[1], -1);
}

TEST(ReadOff, other_headers_are_refused_clearly) {
  expect_error<InvalidInputError>([] { read_off_text("OFF BINARY\n"); }, {"t.off:1:", "binary OFF is not supported"});
  expect_error<InvalidInputError>([] { read_off_text("4OFF\n1 0 0\n0 0 0 0\n"); }, {"t.off:1:", "unsupported OFF variant"});
  expect_error<InvalidInputError>([] { read_off_text("PLY\n"); }, {"t.off:1:", "not an OFF file"});
  expect_error<InvalidInputError>([] { read_off_text("# only a comment\n"); }, {"t.off:", "before the OFF header"});
}

}  // namespace
}  // namespace meshfit

namespace meshfit {

TEST(ReadOff, face_past_the_header_count_is_refused_not_dropped) {
  test::TempDir dir;
  const auto path = dir / "extra.off";
  test::write_file(path, "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n");
  try {
    read_mesh(path);
    FAIL() << "a face past the header's count was dropped silently";
  } catch (const InvalidInputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path.string()), std::string::npos) << m;
    EXPECT_NE(m.find(":8:"), std::string::npos) << m;
    EXPECT_NE(m.find("header"), std::string::npos) << m;
  }
}

}  // namespace meshfit
