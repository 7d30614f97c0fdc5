#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "meshfit/core/error.h"
#include "meshfit/mesh/detail/mesh_readers.h"
#include "meshfit/mesh/detail/text_cursor.h"

namespace meshfit::detail {
namespace {

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<PlyType> parse_type(std::string_view name) {
  struct Entry {
    std::string_view name;
    PlyType type;
  };
  static constexpr std::array<Entry, 16> table{{
      {"char", PlyType::int8},     {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},   {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16}, {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},   {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32}, {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64},
  }};
  for (const Entry& e : table) {
    if (e.name == name) return e.type;
  }
  return std::nullopt;
}

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::int8:
    case PlyType::uint8: return 1;
    case PlyType::int16:
    case PlyType::uint16: return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32: return 4;
    case PlyType::float64: return 8;
  }
  return 1;
}

bool is_integer(PlyType t) { return t != PlyType::float32 && t != PlyType::float64; }

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::uint8;  // lists only
  PlyType type = PlyType::float32;      // the scalar, or the list items
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t line = 0;  // header line of the element
  std::vector<PlyProperty> properties;
  // Smallest size of one record: scalars plus the count of each list (binary bytes).
  std::size_t min_binary_size() const {
    std::size_t s = 0;
    for (const PlyProperty& p : properties) s += type_size(p.is_list ? p.count_type : p.type);
    return s;
  }
};

// Which property holds what, for the vertex and face elements.
enum class Role : std::uint8_t { skip, x, y, z, indices };

struct PlyHeader {
  MeshFormat format = MeshFormat::ply_ascii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  // first byte after end_header's line
  std::uint64_t data_line = 0;  // line of the first data byte (ASCII)
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

PlyHeader parse_header(std::string_view data, const std::string& source) {
  PlyHeader header;
  std::uint64_t line_no = 0;
  std::size_t pos = 0;
  bool have_format = false;
  auto fail = [&](const std::string& problem) -> void {
    throw InvalidInputError(source + ":" + std::to_string(line_no) + ": " + problem);
  };
  for (;;) {
    if (pos >= data.size()) {
      ++line_no;
      fail(line_no == 1 ? "file is empty" : "truncated: the PLY header has no end_header line");
    }
    const std::size_t end = data.find('\n', pos);
    const std::string_view line = data.substr(pos, end == std::string_view::npos ? data.size() - pos : end - pos);
    pos = end == std::string_view::npos ? data.size() : end + 1;
    ++line_no;
    const std::vector<std::string_view> w = split_words(line);
    if (line_no == 1) {
      if (w.size() != 1 || w[0] != "ply") fail("not a PLY file: the first line must be 'ply'");
      continue;
    }
    if (w.empty()) continue;
    const std::string_view key = w[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (w.size() != 3) fail("bad format line: expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (w[1] == "ascii") {
        header.format = MeshFormat::ply_ascii;
      } else if (w[1] == "binary_little_endian") {
        header.format = MeshFormat::ply_binary_le;
      } else if (w[1] == "binary_big_endian") {
        header.format = MeshFormat::ply_binary_be;
      } else {
        fail("bad format line: unknown PLY format " + quote_token(w[1]) +
             " (expected ascii, binary_little_endian or binary_big_endian)");
      }
      if (w[2] != "1.0" && w[2] != "1") fail("unsupported PLY version " + quote_token(w[2]) + " (expected 1.0)");
      have_format = true;
    } else if (key == "element") {
      if (w.size() != 3) fail("bad element line: expected 'element NAME COUNT'");
      PlyElement e;
      e.name = std::string(w[1]);
      e.line = line_no;
      if (parse_integer(w[2], e.count) != NumberStatus::ok) {
        fail("bad element count " + quote_token(w[2]) + " for element '" + e.name + "'");
      }
      for (const PlyElement& other : header.elements) {
        if (other.name == e.name) fail("element '" + e.name + "' is declared twice");
      }
      header.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (header.elements.empty()) fail("property line before any element line");
      PlyProperty p;
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5) fail("bad property line: expected 'property list COUNTTYPE ITEMTYPE NAME'");
        const auto count_type = parse_type(w[2]);
        const auto item_type = parse_type(w[3]);
        if (!count_type || !item_type) fail("unknown property type " + quote_token(count_type ? w[3] : w[2]));
        if (!is_integer(*count_type)) fail("list count type must be an integer type, not " + quote_token(w[2]));
        p.is_list = true;
        p.count_type = *count_type;
        p.type = *item_type;
        p.name = std::string(w[4]);
      } else {
        if (w.size() != 3) fail("bad property line: expected 'property TYPE NAME'");
        const auto type = parse_type(w[1]);
        if (!type) fail("unknown property type " + quote_token(w[1]));
        p.type = *type;
        p.name = std::string(w[2]);
      }
      header.elements.back().properties.push_back(std::move(p));
    } else if (key == "end_header") {
      if (w.size() != 1) fail("bad end_header line");
      break;
    } else {
      fail("unknown PLY header line starting with " + quote_token(key));
    }
  }
  if (!have_format) {
    throw InvalidInputError(source + ": bad PLY header: no format line");
  }
  header.data_offset = pos;
  header.data_line = line_no + 1;
  return header;
}

std::uint64_t byte_swap(std::uint64_t v, std::size_t size) {
  std::uint64_t r = 0;
  for (std::size_t i = 0; i < size; ++i) r |= ((v >> (8 * i)) & 0xff) << (8 * (size - 1 - i));
  return r;
}

// Reads one binary scalar; `swap` when the file's byte order is not the machine's.
template <class T>
T load(const char* p, bool swap) {
  if constexpr (sizeof(T) == 1) {
    T v;
    std::memcpy(&v, p, 1);
    return v;
  } else {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t, std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U u;
    std::memcpy(&u, p, sizeof(U));
    if (swap) u = static_cast<U>(byte_swap(u, sizeof(U)));
    return std::bit_cast<T>(u);
  }
}

double load_double(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::int8: return load<std::int8_t>(p, swap);
    case PlyType::uint8: return load<std::uint8_t>(p, swap);
    case PlyType::int16: return load<std::int16_t>(p, swap);
    case PlyType::uint16: return load<std::uint16_t>(p, swap);
    case PlyType::int32: return load<std::int32_t>(p, swap);
    case PlyType::uint32: return load<std::uint32_t>(p, swap);
    case PlyType::float32: return load<float>(p, swap);
    case PlyType::float64: return load<double>(p, swap);
  }
  return 0;
}

std::int64_t load_integer(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::int8: return load<std::int8_t>(p, swap);
    case PlyType::uint8: return load<std::uint8_t>(p, swap);
    case PlyType::int16: return load<std::int16_t>(p, swap);
    case PlyType::uint16: return load<std::uint16_t>(p, swap);
    case PlyType::int32: return load<std::int32_t>(p, swap);
    case PlyType::uint32: return load<std::uint32_t>(p, swap);
    case PlyType::float32:
    case PlyType::float64: break;
  }
  return 0;
}

class PlyReader {
 public:
  PlyReader(std::string_view data, PolygonSoup& soup, const PlyHeader& header)
      : data_(data), soup_(soup), header_(header), swap_(needs_swap(header.format)) {}

  void read() {
    find_roles();
    if (header_.format == MeshFormat::ply_ascii) {
      read_ascii();
    } else {
      read_binary();
    }
  }

 private:
  static bool needs_swap(MeshFormat f) {
    const bool big = f == MeshFormat::ply_binary_be;
    return big != (std::endian::native == std::endian::big);
  }

  // Marks x, y, z of the vertex element and the index list of the face element.
  void find_roles() {
    roles_.resize(header_.elements.size());
    const PlyElement* vertex = nullptr;
    const PlyElement* face = nullptr;
    for (std::size_t e = 0; e < header_.elements.size(); ++e) {
      const PlyElement& el = header_.elements[e];
      roles_[e].assign(el.properties.size(), Role::skip);
      if (el.name == "vertex") {
        vertex = &el;
        for (const char* axis : {"x", "y", "z"}) {
          bool found = false;
          for (std::size_t i = 0; i < el.properties.size(); ++i) {
            const PlyProperty& p = el.properties[i];
            if (p.name != axis) continue;
            if (p.is_list) fail_header(el, std::string("vertex property '") + axis + "' is a list");
            roles_[e][i] = axis[0] == 'x' ? Role::x : axis[0] == 'y' ? Role::y : Role::z;
            found = true;
            break;
          }
          if (!found) fail_header(el, std::string("the vertex element has no '") + axis + "' property");
        }
      } else if (el.name == "face") {
        face = &el;
        bool found = false;
        for (std::size_t i = 0; i < el.properties.size(); ++i) {
          const PlyProperty& p = el.properties[i];
          if (p.name != "vertex_indices" && p.name != "vertex_index") continue;
          if (!p.is_list) fail_header(el, "face property '" + p.name + "' is not a list");
          if (!is_integer(p.type)) fail_header(el, "face property '" + p.name + "' holds non-integer values");
          roles_[e][i] = Role::indices;
          found = true;
          break;
        }
        if (!found && el.count > 0) fail_header(el, "the face element has no 'vertex_indices' list");
      }
    }
    if (face != nullptr && face->count > 0 && vertex == nullptr) {
      fail_header(*face, "faces but no vertex element");
    }
  }

  [[noreturn]] void fail_header(const PlyElement& el, const std::string& problem) const {
    throw InvalidInputError(soup_.source + ":" + std::to_string(el.line) + ": " + problem);
  }

  // Reserves for at most `max_records` records: never more than the bytes left can hold.
  void reserve_for(const PlyElement& el, std::size_t e, std::uint64_t max_records, std::uint64_t bytes_per_index) {
    const std::uint64_t n = std::min(el.count, max_records);
    const std::uint64_t left = data_.size() - pos_;
    if (el.name == "vertex") {
      soup_.positions.reserve(n);
    } else if (el.name == "face") {
      soup_.face_offsets.reserve(n + 1);
      soup_.face_lines.reserve(n);
      for (std::size_t i = 0; i < el.properties.size(); ++i) {
        if (roles_[e][i] == Role::indices) {
          const std::uint64_t item =
              header_.format == MeshFormat::ply_ascii ? bytes_per_index : type_size(el.properties[i].type);
          soup_.face_indices.reserve(std::min<std::uint64_t>(3 * n, left / item));
        }
      }
    }
  }

  // A claim far beyond what the bytes left can hold is refused at once; a file a little
  // short is read until it ends, to say where.
  void check_claim(const PlyElement& el, std::uint64_t max_records, const std::string& record_size) const {
    if (el.count <= 2 * max_records + 16) return;
    throw InvalidInputError(soup_.source + ":" + std::to_string(el.line) + ": header claims " +
                            std::to_string(el.count) + " '" + el.name + "' records of " + record_size +
                            " but the file has only " + std::to_string(data_.size() - pos_) +
                            " bytes left at byte offset " + std::to_string(pos_));
  }

  // --- binary

  [[noreturn]] void fail_truncated(const PlyElement& el, std::uint64_t record, std::size_t record_start) const {
    throw InvalidInputError(soup_.source + ": truncated: the file ends inside element '" + el.name + "' (" +
                            std::to_string(el.count) + " records) at record " + std::to_string(record) +
                            " (byte offset " + std::to_string(record_start) + ")");
  }

  void read_binary() {
    pos_ = header_.data_offset;
    for (std::size_t e = 0; e < header_.elements.size(); ++e) {
      const PlyElement& el = header_.elements[e];
      const std::size_t min_size = el.min_binary_size();
      const std::uint64_t left = data_.size() - pos_;
      if (min_size == 0) continue;  // no properties: nothing stored
      check_claim(el, left / min_size, "at least " + std::to_string(min_size) + " bytes");
      reserve_for(el, e, left / min_size, 1);
      const std::vector<Role>& roles = roles_[e];
      for (std::uint64_t r = 0; r < el.count; ++r) {
        const std::size_t record_start = pos_;
        Vec3 p = Vec3::Zero();
        for (std::size_t i = 0; i < el.properties.size(); ++i) {
          const PlyProperty& prop = el.properties[i];
          if (!prop.is_list) {
            const std::size_t s = type_size(prop.type);
            if (data_.size() - pos_ < s) fail_truncated(el, r, record_start);
            switch (roles[i]) {
              case Role::x: p.x() = load_double(data_.data() + pos_, prop.type, swap_); break;
              case Role::y: p.y() = load_double(data_.data() + pos_, prop.type, swap_); break;
              case Role::z: p.z() = load_double(data_.data() + pos_, prop.type, swap_); break;
              default: break;
            }
            pos_ += s;
            continue;
          }
          const std::size_t cs = type_size(prop.count_type);
          if (data_.size() - pos_ < cs) fail_truncated(el, r, record_start);
          const std::int64_t n = load_integer(data_.data() + pos_, prop.count_type, swap_);
          if (n < 0) {
            throw InvalidInputError(soup_.source + ": negative list count " + std::to_string(n) + " in element '" +
                                    el.name + "' at record " + std::to_string(r) + " (byte offset " +
                                    std::to_string(pos_) + ")");
          }
          pos_ += cs;
          const std::size_t is = type_size(prop.type);
          if (static_cast<std::uint64_t>(n) > (data_.size() - pos_) / is) {
            throw InvalidInputError(soup_.source + ": truncated: list '" + prop.name + "' of element '" + el.name +
                                    "' claims " + std::to_string(n) + " items (" + std::to_string(n * is) +
                                    " bytes) but the file ends " + std::to_string(data_.size() - pos_) +
                                    " bytes later, at record " + std::to_string(r) + " (byte offset " +
                                    std::to_string(record_start) + ")");
          }
          if (roles[i] == Role::indices) {
            check_face_size(n, r, record_start, 0);
            for (std::int64_t k = 0; k < n; ++k) {
              soup_.face_indices.push_back(load_integer(data_.data() + pos_ + k * is, prop.type, swap_));
            }
          }
          pos_ += n * is;
        }
        finish_record(el, p, 0);
      }
    }
    // As in OFF: more after the last element means the header's counts (or types) are wrong, so
    // refuse rather than drop data. Trailing whitespace (a final newline some writers add) is fine.
    std::size_t end = data_.size();
    while (end > pos_ && is_blank(data_[end - 1])) --end;
    if (end > pos_) {
      throw InvalidInputError(soup_.source + ": " + std::to_string(data_.size() - pos_) + " bytes of data after the " +
                              elements_announced() + " the header announces, at byte offset " + std::to_string(pos_) +
                              ": the header's counts or property types are wrong (nothing was read past this offset)");
    }
  }

  // --- ASCII

  void read_ascii() {
    TextCursor in(data_.substr(header_.data_offset), soup_.source);
    in_ = &in;
    for (std::size_t e = 0; e < header_.elements.size(); ++e) {
      const PlyElement& el = header_.elements[e];
      // Each value takes at least 2 bytes ("0 "); the last one may lack its separator.
      const std::uint64_t min_size = 2 * std::max<std::size_t>(1, el.properties.size());
      if (el.properties.empty()) continue;
      pos_ = header_.data_offset + in.offset();
      const std::uint64_t max_records = (in.remaining() + 1) / min_size;
      check_claim(el, max_records, std::to_string(el.properties.size()) + " values");
      reserve_for(el, e, max_records, 2);
      const std::vector<Role>& roles = roles_[e];
      for (std::uint64_t r = 0; r < el.count; ++r) {
        Vec3 p = Vec3::Zero();
        std::uint64_t record_line = 0;
        for (std::size_t i = 0; i < el.properties.size(); ++i) {
          const PlyProperty& prop = el.properties[i];
          const std::string_view t = next_value(el, r, prop);
          if (i == 0) record_line = header_.data_line + in.line() - 1;
          if (!prop.is_list) {
            const double v = to_double(t, prop, el, r);
            if (roles[i] == Role::x) p.x() = v;
            if (roles[i] == Role::y) p.y() = v;
            if (roles[i] == Role::z) p.z() = v;
            continue;
          }
          std::int64_t n = 0;
          if (parse_integer(t, n) != NumberStatus::ok || n < 0) {
            fail_ascii("bad list count " + quote_token(t) + " for '" + prop.name + "' of " + el.name + " " +
                       std::to_string(r));
          }
          if (static_cast<std::uint64_t>(n) > in.remaining() / 2 + 1) {
            fail_ascii("truncated: " + el.name + " " + std::to_string(r) + " claims " + std::to_string(n) +
                       " items in '" + prop.name + "' but only " + std::to_string(in.remaining()) +
                       " bytes are left in the file");
          }
          if (roles[i] == Role::indices) check_face_size(n, r, 0, record_line);
          for (std::int64_t k = 0; k < n; ++k) {
            const std::string_view item = next_value(el, r, prop);
            if (roles[i] == Role::indices) {
              std::int64_t index = 0;
              if (parse_integer(item, index) != NumberStatus::ok) {
                fail_ascii("not a vertex index: " + quote_token(item) + " (in face " + std::to_string(r) + ")");
              }
              soup_.face_indices.push_back(index);
            } else {
              to_double(item, prop, el, r);
            }
          }
        }
        finish_record(el, p, record_line);
      }
    }
    // As in OFF: more after the last element means the header's counts are wrong.
    if (!in.token().empty()) {
      fail_ascii("more data after the " + elements_announced() +
                 " the header announces: the header's counts are wrong (nothing was read past this line)");
    }
    in_ = nullptr;
  }

  std::string_view next_value(const PlyElement& el, std::uint64_t r, const PlyProperty& prop) {
    const std::string_view t = in_->token();
    if (t.empty()) {
      fail_ascii("truncated: the file ends in " + el.name + " " + std::to_string(r) + " of " +
                 std::to_string(el.count) + " (reading '" + prop.name + "')");
    }
    return t;
  }

  double to_double(std::string_view t, const PlyProperty& prop, const PlyElement& el, std::uint64_t r) const {
    double v = 0;
    const NumberStatus s = parse_double(t, v);
    if (s == NumberStatus::not_a_number) {
      fail_ascii("not a number: " + quote_token(t) + " (property '" + prop.name + "' of " + el.name + " " +
                 std::to_string(r) + ")");
    }
    if (s == NumberStatus::out_of_range) {
      fail_ascii("number out of range: " + quote_token(t) + " (property '" + prop.name + "' of " + el.name + " " +
                 std::to_string(r) + ")");
    }
    return v;
  }

  [[noreturn]] void fail_ascii(const std::string& problem) const {
    throw InvalidInputError(soup_.source + ":" + std::to_string(header_.data_line + in_->line() - 1) + ": " + problem);
  }

  // --- shared

  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

  // "3 'vertex' and 1 'face' records" for messages.
  std::string elements_announced() const {
    std::string s;
    for (std::size_t e = 0; e < header_.elements.size(); ++e) {
      const PlyElement& el = header_.elements[e];
      s += (e == 0 ? "" : e + 1 == header_.elements.size() ? " and " : ", ") + std::to_string(el.count) + " '" + el.name + "'";
    }
    return (s.empty() ? "no" : s) + " records";
  }

  void check_face_size(std::int64_t n, std::uint64_t r, std::size_t record_start, std::uint64_t line) const {
    if (n >= 3) return;
    const std::string problem = "face " + std::to_string(r) + " has " + std::to_string(n) +
                                (n == 1 ? " vertex" : " vertices") + " (at least 3 needed)";
    if (header_.format == MeshFormat::ply_ascii) {
      throw InvalidInputError(soup_.source + ":" + std::to_string(line) + ": " + problem);
    }
    throw InvalidInputError(soup_.source + ": " + problem + " at record " + std::to_string(r) + " (byte offset " +
                            std::to_string(record_start) + ")");
  }

  void finish_record(const PlyElement& el, const Vec3& p, std::uint64_t line) {
    if (el.name == "vertex") {
      soup_.positions.push_back(p);
    } else if (el.name == "face") {
      soup_.face_offsets.push_back(soup_.face_indices.size());
      soup_.face_lines.push_back(line);
    }
  }

  std::string_view data_;
  PolygonSoup& soup_;
  const PlyHeader& header_;
  bool swap_;
  std::vector<std::vector<Role>> roles_;
  std::size_t pos_ = 0;
  TextCursor* in_ = nullptr;
};

}  // namespace

PolygonSoup read_ply(std::string_view data, std::string source) {
  PolygonSoup soup;
  soup.source = std::move(source);
  const PlyHeader header = parse_header(data, soup.source);
  soup.format = header.format;
  PlyReader(data, soup, header).read();
  return soup;
}

}  // namespace meshfit::detail
