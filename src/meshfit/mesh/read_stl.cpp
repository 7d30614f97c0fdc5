#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "meshfit/core/error.h"
#include "meshfit/mesh/detail/mesh_readers.h"
#include "meshfit/mesh/detail/text_cursor.h"

namespace meshfit::detail {
namespace {

constexpr std::size_t header_bytes = 84;  // 80-byte comment + uint32 triangle count
constexpr std::size_t triangle_bytes = 50;  // normal, 3 vertices (12 floats), uint16 attribute

std::uint32_t load_u32_le(const char* p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24;
}

float load_float_le(const char* p) { return std::bit_cast<float>(load_u32_le(p)); }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const char ca = (a[i] >= 'A' && a[i] <= 'Z') ? static_cast<char>(a[i] - 'A' + 'a') : a[i];
    if (ca != b[i]) return false;
  }
  return true;
}

bool starts_with_solid(std::string_view data) {
  std::size_t i = 0;
  while (i < data.size() && (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')) ++i;
  return data.size() - i >= 5 && iequals(data.substr(i, 5), "solid");
}

// Text has no control bytes other than whitespace.
bool looks_like_text(std::string_view data) {
  for (const char ch : data.substr(0, 4096)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') return false;
  }
  return true;
}

void read_binary(std::string_view data, PolygonSoup& soup) {
  const std::uint64_t n = load_u32_le(data.data() + 80);
  soup.positions.reserve(3 * n);
  soup.face_offsets.reserve(n + 1);
  soup.face_lines.reserve(n);
  soup.face_indices.reserve(3 * n);
  const char* p = data.data() + header_bytes;
  for (std::uint64_t t = 0; t < n; ++t, p += triangle_bytes) {
    for (int k = 0; k < 3; ++k) {
      const char* v = p + 12 + 12 * k;
      // Non-finite values are kept as read: the mesh builder reports them.
      soup.positions.emplace_back(load_float_le(v), load_float_le(v + 4), load_float_le(v + 8));
      soup.face_indices.push_back(static_cast<std::int64_t>(3 * t + k));
    }
    soup.face_offsets.push_back(soup.face_indices.size());
    soup.face_lines.push_back(0);
  }
}

void read_ascii(std::string_view data, PolygonSoup& soup) {
  TextCursor in(data, soup.source);
  // `context` is a callable naming where we are, called only on failure.
  auto expect = [&](std::string_view keyword, const auto& context) {
    const std::string_view t = in.token();
    if (t.empty()) in.fail("truncated: the file ends " + context() + " (expected '" + std::string(keyword) + "')");
    if (!iequals(t, keyword)) {
      in.fail("expected '" + std::string(keyword) + "' " + context() + " but found " + quote_token(t));
    }
  };
  std::size_t n_solids = 0;
  while (!in.at_end()) {
    expect("solid", [&] { return std::string(n_solids == 0 ? "at the start" : "after 'endsolid'"); });
    ++n_solids;
    in.skip_line();  // the solid's name
    for (;;) {
      const auto where = [&soup] { return "in facet " + std::to_string(soup.n_faces()); };
      const std::string_view t = in.token();
      if (t.empty()) in.fail("truncated: the file ends inside a solid (no 'endsolid' after facet " + std::to_string(soup.n_faces()) + ")");
      if (iequals(t, "endsolid")) {
        in.skip_line();
        break;
      }
      if (!iequals(t, "facet")) in.fail("expected 'facet' or 'endsolid' but found " + quote_token(t));
      const std::uint64_t line = in.line();
      expect("normal", where);
      for (const char* c : {"x", "y", "z"}) {
        in.to_double(in.token_in_line(), [&] { return std::string("the normal's ") + c + " " + where(); });
      }
      expect("outer", where);
      expect("loop", where);
      std::size_t k = 0;
      for (;;) {
        const std::string_view v = in.token();
        if (v.empty()) in.fail("truncated: the file ends " + where());
        if (iequals(v, "endloop")) break;
        if (!iequals(v, "vertex")) in.fail("expected 'vertex' or 'endloop' " + where() + " but found " + quote_token(v));
        Vec3 p;
        p.x() = in.to_double(in.token_in_line(), [&] { return "a vertex x coordinate " + where(); });
        p.y() = in.to_double(in.token_in_line(), [&] { return "a vertex y coordinate " + where(); });
        p.z() = in.to_double(in.token_in_line(), [&] { return "a vertex z coordinate " + where(); });
        soup.face_indices.push_back(static_cast<std::int64_t>(soup.positions.size()));
        soup.positions.push_back(p);
        ++k;
      }
      if (k < 3) in.fail("facet " + std::to_string(soup.n_faces()) + " has " + std::to_string(k) + " vertices (at least 3 needed)");
      expect("endfacet", where);
      soup.face_offsets.push_back(soup.face_indices.size());
      soup.face_lines.push_back(line);
    }
  }
}

}  // namespace

PolygonSoup read_stl(std::string_view data, std::string source) {
  PolygonSoup soup;
  soup.source = std::move(source);
  soup.merge_coincident_vertices = true;
  const std::uint64_t claimed = data.size() >= header_bytes ? load_u32_le(data.data() + 80) : 0;
  const std::uint64_t needed = header_bytes + triangle_bytes * claimed;
  if (data.size() >= header_bytes && data.size() == needed) {
    soup.format = MeshFormat::stl_binary;
    read_binary(data, soup);
    return soup;
  }
  auto size_error = [&] {
    if (data.size() < header_bytes) {
      return InvalidInputError(soup.source + ": not an STL file: it does not start with 'solid' and has only " +
                               std::to_string(data.size()) + " bytes, fewer than the 84 of a binary STL header");
    }
    return InvalidInputError(soup.source + ": binary STL header says " + std::to_string(claimed) + " triangles (needs " +
                             std::to_string(needed) + " bytes) but the file has " + std::to_string(data.size()) +
                             " bytes");
  };
  if (!starts_with_solid(data)) throw size_error();
  soup.format = MeshFormat::stl_ascii;
  try {
    read_ascii(data, soup);
  } catch (const InvalidInputError&) {
    // A binary file may start with "solid" too: then the size is what is wrong.
    if (!looks_like_text(data)) throw size_error();
    throw;
  }
  return soup;
}

}  // namespace meshfit::detail
