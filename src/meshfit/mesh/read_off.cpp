#include <algorithm>
#include <cstdint>
#include <string>

#include "meshfit/mesh/detail/mesh_readers.h"
#include "meshfit/mesh/detail/text_cursor.h"

namespace meshfit::detail {
namespace {

// The shortest text a vertex ("0 0 0\n") and a face ("3 0 1 2\n") can take.
constexpr std::uint64_t min_vertex_bytes = 6;
constexpr std::uint64_t min_face_bytes = 8;

// True for OFF, COFF, NOFF, CNOFF, STOFF, STCNOFF, ...: the optional prefixes only add
// values after x y z on vertex lines, which are skipped.
bool is_off_keyword(std::string_view k) {
  if (k.size() < 3 || k.substr(k.size() - 3) != "OFF") return false;
  std::string_view prefix = k.substr(0, k.size() - 3);
  if (prefix.starts_with("ST")) prefix.remove_prefix(2);
  if (prefix.starts_with("C")) prefix.remove_prefix(1);
  if (prefix.starts_with("N")) prefix.remove_prefix(1);
  return prefix.empty();
}

std::string vertices(std::uint64_t n) { return std::to_string(n) + (n == 1 ? " vertex" : " vertices"); }
std::string faces(std::uint64_t n) { return std::to_string(n) + (n == 1 ? " face" : " faces"); }

}  // namespace

PolygonSoup read_off(std::string_view data, std::string source) {
  PolygonSoup soup;
  soup.source = std::move(source);
  soup.format = MeshFormat::off;
  TextCursor in(data, soup.source, {.comment = '#'});

  // Header: keyword, then the counts (on the same line or the next ones).
  const std::string_view keyword = in.token();
  if (keyword.empty()) in.fail("file ends before the OFF header");
  if (!is_off_keyword(keyword)) {
    if (keyword.ends_with("OFF")) in.fail("unsupported OFF variant " + quote_token(keyword) + " (only 3D OFF is read)");
    in.fail("not an OFF file: expected 'OFF' but found " + quote_token(keyword));
  }
  std::string_view token = in.token();
  if (token == "BINARY") in.fail("binary OFF is not supported; convert it to text OFF, PLY or STL");
  const auto n_vertices = in.to_integer<std::uint64_t>(token, "the vertex count");
  const auto n_faces = in.to_integer<std::uint64_t>(in.token(), "the face count");
  if (!in.at_line_end()) in.to_integer<std::uint64_t>(in.token_in_line(), "the edge count");
  const std::uint64_t header_line = in.line();
  in.skip_line();

  // Bound the claims by the bytes left before reserving anything. A claim far beyond what the
  // bytes can hold is refused at once; a file a little short is read until it ends, to say where.
  const std::uint64_t max_vertices = (in.remaining() + 1) / min_vertex_bytes;  // the last line may lack '\n'
  const std::uint64_t max_faces = (in.remaining() + 1) / min_face_bytes;
  if (n_vertices > 2 * max_vertices + 16 || n_faces > 2 * max_faces + 16) {
    const std::string claim = n_vertices > 2 * max_vertices + 16 ? vertices(n_vertices) : faces(n_faces);
    in.fail_at(header_line, "header claims " + claim + " but the file has only " + std::to_string(data.size()) +
                                " bytes");
  }
  soup.positions.reserve(std::min(n_vertices, max_vertices));
  soup.face_offsets.reserve(std::min(n_faces, max_faces) + 1);
  soup.face_lines.reserve(std::min(n_faces, max_faces));
  soup.face_indices.reserve(3 * std::min(n_faces, max_faces));

  // Vertices: x y z, then anything (colours, normals, texture coordinates) up to the line end.
  for (std::uint64_t v = 0; v < n_vertices; ++v) {
    const std::string_view x = in.token();
    if (x.empty()) {
      in.fail("truncated: expected " + vertices(n_vertices) + " but the file ends after " + std::to_string(v));
    }
    Vec3 p;
    p.x() = in.to_double(x, [&] { return "the x coordinate of vertex " + std::to_string(v); });
    p.y() = in.to_double(in.token_in_line(), [&] { return "the y coordinate of vertex " + std::to_string(v); });
    p.z() = in.to_double(in.token_in_line(), [&] { return "the z coordinate of vertex " + std::to_string(v); });
    soup.positions.push_back(p);
    in.skip_line();
  }

  // Faces: k i1 .. ik, then optional colour values up to the line end.
  for (std::uint64_t f = 0; f < n_faces; ++f) {
    const std::string_view k_token = in.token();
    if (k_token.empty()) {
      in.fail("truncated: expected " + faces(n_faces) + " but the file ends after " + std::to_string(f));
    }
    const std::uint64_t line = in.line();
    const auto k = in.to_integer<std::int64_t>(k_token, [&] { return "the vertex count of face " + std::to_string(f); });
    if (k < 3) in.fail("face " + std::to_string(f) + " has " + std::to_string(k) + " vertices (at least 3 needed)");
    if (static_cast<std::uint64_t>(k) > in.remaining() / 2 + 1) {
      in.fail("face " + std::to_string(f) + " claims " + std::to_string(k) + " vertices but only " +
              std::to_string(in.remaining()) + " bytes are left in the file");
    }
    for (std::int64_t i = 0; i < k; ++i) {
      const std::string_view t = in.token_in_line();
      if (t.empty()) {
        in.fail("face " + std::to_string(f) + " claims " + std::to_string(k) + " vertices but the line has only " +
                std::to_string(i));
      }
      soup.face_indices.push_back(
          in.to_integer<std::int64_t>(t, [&] { return "a vertex index of face " + std::to_string(f); }));
    }
    soup.face_offsets.push_back(soup.face_indices.size());
    soup.face_lines.push_back(line);
    in.skip_line();
  }
  // More after the last face means the header's counts are wrong: refuse rather than drop faces.
  if (!in.token().empty()) {
    in.fail("more data after the " + faces(n_faces) +
            " the header announces: the header's counts are wrong (nothing was read past this line)");
  }
  return soup;
}

}  // namespace meshfit::detail
