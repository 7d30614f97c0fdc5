#include <bit>
#include <cstring>
#include <string>

#include "meshfit/mesh/read_mesh.h"
#include "mesh_test_util.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using test::expect_error;

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_f32(std::string& s, float v) { put_u32(s, std::bit_cast<std::uint32_t>(v)); }

// A binary STL of n triangles; the 80-byte header starts with `header`.
std::string binary_stl(std::uint32_t n, const std::string& header, std::uint32_t claimed) {
  std::string s = header;
  s.resize(80, '\0');
  put_u32(s, claimed);
  for (std::uint32_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) put_f32(s, 0);
    const float base = static_cast<float>(t);
    for (const float v : {base, 0.f, 0.f, base + 1, 0.f, 0.f, base, 1.f, 0.1f}) put_f32(s, v);
    s.append(2, '\0');
  }
  return s;
}

TEST(ReadStl, binary_gives_three_vertices_per_facet_and_asks_for_merging) {
  const PolygonSoup soup = read_mesh_buffer(binary_stl(4, "binary", 4), MeshFormat::stl_binary, "b.stl");
  EXPECT_EQ(soup.format, MeshFormat::stl_binary);
  EXPECT_TRUE(soup.merge_coincident_vertices);
  ASSERT_EQ(soup.n_faces(), 4u);
  ASSERT_EQ(soup.n_vertices(), 12u);
  EXPECT_EQ(soup.positions[3 * 2 + 2], Vec3(2, 1, 0.1f));
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    EXPECT_EQ(soup.face(f)[0], static_cast<std::int64_t>(3 * f));
  }
}

TEST(ReadStl, binary_starting_with_solid_is_decided_by_its_size) {
  const PolygonSoup soup = read_mesh_buffer(binary_stl(2, "solid but binary", 2), MeshFormat::stl_ascii, "b.stl");
  EXPECT_EQ(soup.format, MeshFormat::stl_binary);
  EXPECT_EQ(soup.n_faces(), 2u);
}

TEST(ReadStl, truncated_binary_is_refused_with_sizes) {
  test::TempDir dir;
  std::string data = binary_stl(3, "binary", 3);
  data.resize(data.size() - 20);
  test::write_file(dir / "cut.stl", data);
  expect_error<InvalidInputError>([&] { read_mesh(dir / "cut.stl"); },
                                  {(dir / "cut.stl").string() + ": binary STL header says 3 triangles",
                                   "needs 234 bytes", "has 214 bytes"});
  // Also when the header starts with "solid".
  data = binary_stl(3, "solid x", 3);
  data.resize(data.size() - 20);
  expect_error<InvalidInputError>([&] { read_mesh_buffer(data, MeshFormat::stl_binary, "s.stl"); },
                                  {"s.stl: binary STL header says 3 triangles"});
  // And a huge count in a short file.
  expect_error<InvalidInputError>([&] { read_mesh_buffer(binary_stl(1, "x", 4000000000u), MeshFormat::stl_binary, "h.stl"); },
                                  {"h.stl: binary STL header says 4000000000 triangles", "has 134 bytes"});
  expect_error<InvalidInputError>([&] { read_mesh_buffer("abc", MeshFormat::stl_binary, "t.stl"); },
                                  {"t.stl:", "84"});
}

TEST(ReadStl, ascii_with_several_solids_polygons_and_any_case) {
  const char* text =
      "solid one\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n"
      "      vertex 0 1 0\n    endloop\n  endfacet\nendsolid one\n"
      "SOLID two\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 1\nVERTEX 1 0 1\nVERTEX 1 1 1\nVERTEX 0 1 1\n"
      "ENDLOOP\nENDFACET\nENDSOLID\n";
  const PolygonSoup soup = read_mesh_buffer(text, MeshFormat::stl_ascii, "a.stl");
  EXPECT_EQ(soup.format, MeshFormat::stl_ascii);
  EXPECT_TRUE(soup.merge_coincident_vertices);
  ASSERT_EQ(soup.n_faces(), 2u);
  EXPECT_EQ(soup.face(1).size(), 4u);
  EXPECT_EQ(soup.n_vertices(), 7u);
  EXPECT_EQ(soup.positions[5], Vec3(1, 1, 1));
  EXPECT_EQ(soup.face_lines[0], 2u);
  EXPECT_EQ(soup.face_lines[1], 11u);
}

TEST(ReadStl, ascii_errors_name_the_line) {
  const std::string head = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
  expect_error<InvalidInputError>([&] { read_mesh_buffer(head + "vertex 0 x 0\nendloop\nendfacet\nendsolid\n",
                                                         MeshFormat::stl_ascii, "a.stl"); },
                                  {"a.stl:6:", "not a number", "'x'"});
  expect_error<InvalidInputError>([&] { read_mesh_buffer(head, MeshFormat::stl_ascii, "a.stl"); },
                                  {"a.stl:", "truncated", "facet 0"});
  expect_error<InvalidInputError>([&] { read_mesh_buffer(head + "endloop\nendfacet\nendsolid\n", MeshFormat::stl_ascii, "a.stl"); },
                                  {"a.stl:6:", "2 vertices", "at least 3"});
  expect_error<InvalidInputError>([&] { read_mesh_buffer(head + "vertex 0 1 0\nendloop\nendfacet\n", MeshFormat::stl_ascii, "a.stl"); },
                                  {"a.stl:", "no 'endsolid'"});
}

}  // namespace
}  // namespace meshfit
