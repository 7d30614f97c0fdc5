#include <bit>
#include <cstring>
#include <string>

#include "meshfit/mesh/read_mesh.h"
#include "mesh_test_util.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using test::expect_error;

PolygonSoup read_ply_text(std::string_view text) { return read_mesh_buffer(text, MeshFormat::ply_ascii, "t.ply"); }

// Appends a value in the given byte order.
template <class T>
void put(std::string& s, T v, bool big_endian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

const char* const square_ascii =
    "ply\nformat ascii 1.0\ncomment two triangles\nobj_info nothing\nelement vertex 4\n"
    "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0 255\n1 0 0 0\n1 1 0 7\n0 1 0 9\n3 0 1 2\n3 0 2 3\n";

TEST(ReadPly, ascii_with_extra_properties) {
  const PolygonSoup soup = read_ply_text(square_ascii);
  EXPECT_EQ(soup.format, MeshFormat::ply_ascii);
  ASSERT_EQ(soup.n_vertices(), 4u);
  ASSERT_EQ(soup.n_faces(), 2u);
  EXPECT_EQ(soup.positions[2], Vec3(1, 1, 0));
  EXPECT_EQ(soup.face(1)[2], 3);
  EXPECT_EQ(soup.face_lines[0], 17u);
  EXPECT_EQ(soup.face_lines[1], 18u);
}

TEST(ReadPly, crlf_header_and_data) {
  std::string text = square_ascii;
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const PolygonSoup soup = read_ply_text(crlf);
  EXPECT_EQ(soup.n_faces(), 2u);
  EXPECT_EQ(soup.positions[3], Vec3(0, 1, 0));
}

// A binary PLY with vertex properties of every scalar type, an ignored list on the vertices,
// faces with a uint16-counted uint32 index list and a trailing property, and an extra element.
std::string binary_square(bool big) {
  std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex 4\nproperty int8 a\nproperty double x\nproperty uchar b\nproperty float32 y\n"
                  "property short c\nproperty int z\nproperty list uchar float normals\nproperty ushort d\n"
                  "property uint e\nelement face 2\nproperty list ushort uint vertex_index\nproperty float64 quality\n"
                  "element edge 1\nproperty list int char ends\nend_header\n";
  const double xs[] = {0, 1.5, 1.5, 0};
  const float ys[] = {0, 0, 2.25f, 2.25f};
  const std::int32_t zs[] = {-1, -1, 3, 3};
  for (int v = 0; v < 4; ++v) {
    put<std::int8_t>(s, -5, big);
    put(s, xs[v], big);
    put<std::uint8_t>(s, 200, big);
    put(s, ys[v], big);
    put<std::int16_t>(s, -300, big);
    put(s, zs[v], big);
    put<std::uint8_t>(s, static_cast<std::uint8_t>(v % 2), big);  // list of 0 or 1 floats
    if (v % 2) put(s, 0.5f, big);
    put<std::uint16_t>(s, 60000, big);
    put<std::uint32_t>(s, 4000000000u, big);
  }
  const std::uint32_t faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& f : faces) {
    put<std::uint16_t>(s, 3, big);
    for (int k = 0; k < 3; ++k) put(s, f[k], big);
    put(s, 0.25, big);
  }
  put<std::int32_t>(s, 2, big);
  put<std::int8_t>(s, 0, big);
  put<std::int8_t>(s, 1, big);
  return s;
}

TEST(ReadPly, binary_little_and_big_endian_with_all_types) {
  for (const bool big : {false, true}) {
    const PolygonSoup soup = read_mesh_buffer(binary_square(big), MeshFormat::ply_ascii, "b.ply");
    EXPECT_EQ(soup.format, big ? MeshFormat::ply_binary_be : MeshFormat::ply_binary_le);
    ASSERT_EQ(soup.n_vertices(), 4u);
    ASSERT_EQ(soup.n_faces(), 2u);
    EXPECT_EQ(soup.positions[1], Vec3(1.5, 0, -1));
    EXPECT_EQ(soup.positions[2], Vec3(1.5, 2.25, 3));
    EXPECT_EQ(soup.face(1)[1], 2);
    EXPECT_EQ(soup.face(1)[2], 3);
  }
}

TEST(ReadPly, header_claiming_a_trillion_vertices_is_refused) {
  test::TempDir dir;
  for (const char* format : {"ascii", "binary_little_endian"}) {
    const auto path = dir / (std::string(format) + ".ply");
    test::write_file(path, std::string("ply\nformat ") + format +
                               " 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
                               "property float z\nend_header\n0 0 0\n");
    expect_error<InvalidInputError>([&] { read_mesh(path); },
                                    {path.string() + ":3:", "header claims 1000000000000 'vertex' records", "only"});
  }
}

TEST(ReadPly, truncated_binary_names_element_record_and_offset) {
  // Given a valid binary PLY cut 5 bytes before its end (inside the last face).
  std::string full = binary_square(false);
  const std::string cut = full.substr(0, full.size() - 6 - 5 - 8);
  test::TempDir dir;
  test::write_file(dir / "cut.ply", cut);
  // Then the error names the element, the record and its byte offset.
  expect_error<InvalidInputError>([&] { read_mesh(dir / "cut.ply"); },
                                  {(dir / "cut.ply").string() + ": truncated", "element 'face'", "at record 1",
                                   "(byte offset "});
  // Cut inside the vertex records.
  const std::string short_vertices = full.substr(0, full.find("end_header\n") + 11 + 30);
  expect_error<InvalidInputError>([&] { read_mesh_buffer(short_vertices, MeshFormat::ply_binary_le, "v.ply"); },
                                  {"v.ply: truncated", "element 'vertex'", "at record 1", "(byte offset "});
}

// As in OFF, data after the elements the header announces means its counts are wrong: refused.
TEST(ReadPly, ascii_data_after_the_last_element_is_refused) {
  expect_error<InvalidInputError>([&] { read_ply_text(std::string(square_ascii) + "3 1 2 3\n"); },
                                  {"t.ply:19:", "more data after the 4 'vertex' and 2 'face' records the header announces",
                                   "counts are wrong"});
  // Blank lines and spaces at the end are not data.
  EXPECT_EQ(read_ply_text(std::string(square_ascii) + "\n  \r\n\n").n_faces(), 2u);
}

TEST(ReadPly, binary_data_after_the_last_element_is_refused) {
  for (const bool big : {false, true}) {
    const std::string full = binary_square(big);
    expect_error<InvalidInputError>([&] { read_mesh_buffer(full + "\x01\x02\x03", MeshFormat::ply_ascii, "b.ply"); },
                                    {"b.ply: 3 bytes of data after the 4 'vertex', 2 'face' and 1 'edge' records the header announces",
                                     "at byte offset " + std::to_string(full.size()), "counts or property types are wrong"});
    // A final newline is not data.
    EXPECT_EQ(read_mesh_buffer(full + "\n", MeshFormat::ply_ascii, "b.ply").n_faces(), 2u);
  }
}

TEST(ReadPly, truncated_ascii_names_the_line) {
  const std::string text = std::string(square_ascii).substr(0, std::string(square_ascii).size() - 4);
  expect_error<InvalidInputError>([&] { read_ply_text(text); }, {"t.ply:18:", "truncated", "face 1"});
}

TEST(ReadPly, list_count_of_255_in_a_short_file_is_refused) {
  const std::string header =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  {
    // ASCII: the count claims more items than the bytes left.
    test::TempDir dir;
    test::write_file(dir / "a.ply", "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0 0\n0 1 0\n255 0 1 2\n");
    expect_error<InvalidInputError>([&] { read_mesh(dir / "a.ply"); },
                                    {(dir / "a.ply").string() + ":13:", "claims 255 items", "bytes are left"});
  }
  {
    test::TempDir dir;
    std::string s = "ply\nformat binary_little_endian 1.0\n" + header;
    for (int i = 0; i < 9; ++i) put(s, 0.0f);
    put<std::uint8_t>(s, 255);
    for (std::int32_t i = 0; i < 3; ++i) put(s, i);
    test::write_file(dir / "b.ply", s);
    expect_error<InvalidInputError>([&] { read_mesh(dir / "b.ply"); },
                                    {(dir / "b.ply").string() + ": truncated", "claims 255 items", "element 'face'",
                                     "at record 0", "byte offset"});
  }
}

TEST(ReadPly, bad_header_lines_are_named) {
  expect_error<InvalidInputError>([] { read_ply_text("ply\nformat binary_middle_endian 1.0\nend_header\n"); },
                                  {"t.ply:2:", "bad format line", "'binary_middle_endian'"});
  expect_error<InvalidInputError>([] { read_ply_text("ply\nformat ascii\nend_header\n"); }, {"t.ply:2:", "bad format line"});
  expect_error<InvalidInputError>([] { read_ply_text("ply\nformat ascii 2.0\nend_header\n"); }, {"t.ply:2:", "version"});
  expect_error<InvalidInputError>([] { read_ply_text("ply\nelement vertex 0\nend_header\n"); }, {"t.ply", "no format line"});
  expect_error<InvalidInputError>([] { read_ply_text("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\n"); },
                                  {"t.ply:4:", "unknown property type", "'quad'"});
  expect_error<InvalidInputError>([] { read_ply_text("ply\nformat ascii 1.0\nelement vertex 1\n"); },
                                  {"t.ply:", "no end_header"});
  expect_error<InvalidInputError>([] { read_ply_text("ply\nformat ascii 1.0\nelement vertex lots\nend_header\n"); },
                                  {"t.ply:3:", "bad element count", "'lots'"});
  expect_error<InvalidInputError>(
      [] { read_ply_text("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n"); },
      {"t.ply:3:", "no 'z' property"});
  expect_error<InvalidInputError>([] { read_ply_text("solid\n"); }, {"t.ply:1:", "not a PLY file"});
}

TEST(ReadPly, non_number_is_an_error_naming_the_line) {
  std::string text = square_ascii;
  text.replace(text.find("1 1 0 7"), 7, "1 one 0 7");
  expect_error<InvalidInputError>([&] { read_ply_text(text); }, {"t.ply:15:", "not a number", "'one'", "vertex 2"});
}

TEST(ReadPly, faces_with_fewer_than_three_vertices_are_refused) {
  std::string text = square_ascii;
  text.replace(text.find("3 0 2 3"), 7, "2 0 2");
  expect_error<InvalidInputError>([&] { read_ply_text(text); }, {"t.ply:18:", "face 1 has 2 vertices"});
}

}  // namespace
}  // namespace meshfit
