#include <cstdint>
#include <cstring>
#include <string>

#include "meshfit/mesh/detail/mesh_readers.h"
#include "meshfit/mesh/detail/text_cursor.h"

namespace meshfit::detail {
namespace {

// "i", "i/t", "i/t/n", "i//n": the part after the vertex index holds only digits, signs and slashes.
bool valid_index_tail(std::string_view tail) {
  if (tail.empty()) return true;
  if (tail.front() != '/') return false;
  int slashes = 0;
  for (const char c : tail) {
    if (c == '/') {
      if (++slashes > 2) return false;
    } else if (!(c >= '0' && c <= '9') && c != '-' && c != '+') {
      return false;
    }
  }
  return true;
}

// Statements other than v and f that are valid OBJ and carry nothing a surface mesh needs.
bool is_ignored_statement(std::string_view k) {
  static constexpr std::string_view ignored[] = {
      "vt", "vn", "vp", "g", "o", "s", "usemtl", "mtllib", "l", "p", "mg", "lod", "maplib", "usemap",
      "bevel", "c_interp", "d_interp", "shadow_obj", "trace_obj", "ctech", "stech", "call", "csh",
      "cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "con"};
  for (const std::string_view i : ignored) {
    if (k == i) return true;
  }
  return false;
}

// Counts the lines that start with "v " and "f " (after blanks), to reserve once: at most one
// entry per line, so never more than the file size justifies.
void reserve(std::string_view data, PolygonSoup& soup) {
  std::size_t n_v = 0;
  std::size_t n_f = 0;
  std::size_t i = 0;
  while (i < data.size()) {
    while (i < data.size() && (data[i] == ' ' || data[i] == '\t')) ++i;
    if (i + 1 < data.size() && (data[i + 1] == ' ' || data[i + 1] == '\t')) {
      n_v += data[i] == 'v';
      n_f += data[i] == 'f';
    }
    const void* nl = std::memchr(data.data() + i, '\n', data.size() - i);
    if (nl == nullptr) break;
    i = static_cast<std::size_t>(static_cast<const char*>(nl) - data.data()) + 1;
  }
  soup.positions.reserve(n_v);
  soup.face_offsets.reserve(n_f + 1);
  soup.face_lines.reserve(n_f);
  soup.face_indices.reserve(3 * n_f);
}

}  // namespace

PolygonSoup read_obj(std::string_view data, std::string source) {
  PolygonSoup soup;
  soup.source = std::move(source);
  soup.format = MeshFormat::obj;
  reserve(data, soup);
  TextCursor in(data, soup.source, {.comment = '#', .continuation = true});

  while (!in.at_end()) {
    const std::string_view keyword = in.token_in_line();
    if (keyword == "v") {
      // v x y z [w] or v x y z r g b: the values after z are ignored.
      auto what = [&](const char* axis) {
        return [&soup, axis] {
          return std::string("the ") + axis + " coordinate of vertex " + std::to_string(soup.positions.size() + 1);
        };
      };
      Vec3 p;
      p.x() = in.to_double(in.token_in_line(), what("x"));
      p.y() = in.to_double(in.token_in_line(), what("y"));
      p.z() = in.to_double(in.token_in_line(), what("z"));
      soup.positions.push_back(p);
    } else if (keyword == "f") {
      const std::uint64_t line = in.line();
      const auto n_known = static_cast<std::int64_t>(soup.positions.size());
      std::size_t count = 0;
      for (std::string_view t = in.token_in_line(); !t.empty(); t = in.token_in_line(), ++count) {
        std::int64_t index = 0;
        std::string_view digits = t.substr(0, t.find('/'));
        const NumberStatus status = parse_integer(digits, index);
        if (status == NumberStatus::out_of_range) in.fail_at(line, "vertex index out of range: " + quote_token(t));
        if (status != NumberStatus::ok || !valid_index_tail(t.substr(digits.size()))) {
          in.fail_at(line, "not a vertex index: " + quote_token(t) + " (expected i, i/t, i/t/n or i//n)");
        }
        if (index == 0) in.fail_at(line, "vertex index 0 in a face (OBJ indices start at 1)");
        if (index < 0) {
          // Relative: -1 is the last vertex read so far.
          if (-index > n_known) {
            in.fail_at(line, "relative vertex index " + std::to_string(index) + " points before the first vertex (" +
                                 std::to_string(n_known) + " vertices read so far)");
          }
          index += n_known;
        } else {
          index -= 1;  // kept even when out of range: the mesh builder reports it
        }
        soup.face_indices.push_back(index);
      }
      if (count < 3) {
        soup.face_indices.resize(soup.face_offsets.back());
        in.fail_at(line, "face with " + std::to_string(count) + (count == 1 ? " vertex" : " vertices") +
                             " (at least 3 needed)");
      }
      soup.face_offsets.push_back(soup.face_indices.size());
      soup.face_lines.push_back(line);
    } else if (!keyword.empty() && !is_ignored_statement(keyword)) {
      // Anything else is not OBJ: refuse rather than drop content silently.
      in.fail("unknown OBJ statement " + quote_token(keyword));
    }
    // vt vn vp g o s usemtl mtllib l p, free-form geometry and comments are skipped.
    in.skip_line();
  }
  return soup;
}

}  // namespace meshfit::detail
