#include "meshfit/mesh/read_mesh.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "meshfit/core/error.h"
#include "meshfit/mesh/detail/mesh_readers.h"

namespace meshfit {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

// The whole file in memory.
std::string load_file(const fs::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw IoError(name + ": no such file");
  if (ec) throw IoError(name + ": cannot read: " + ec.message());
  if (status.type() == fs::file_type::directory) throw IoError(name + ": is a directory, not a mesh file");

  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(name.c_str(), "rb"), &std::fclose);
  if (!file) throw IoError(name + ": cannot open: " + std::strerror(errno));
  std::string content;
  if (status.type() == fs::file_type::regular) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec) content.reserve(size);
  }
  char buffer[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get());
    content.append(buffer, n);
    if (n < sizeof buffer) break;
  }
  if (std::ferror(file.get())) throw IoError(name + ": read failed: " + std::strerror(errno));
  return content;
}

// The format from the first bytes, for files without a known extension.
std::optional<MeshFormat> sniff_format(std::string_view data) {
  if (data.starts_with("ply\n") || data.starts_with("ply\r\n")) return MeshFormat::ply_ascii;
  if (data.size() >= 84) {
    unsigned char b[4];
    std::memcpy(b, data.data() + 80, 4);
    const std::uint64_t n = std::uint64_t{b[0]} | std::uint64_t{b[1]} << 8 | std::uint64_t{b[2]} << 16 |
                            std::uint64_t{b[3]} << 24;
    if (data.size() == 84 + 50 * n) return MeshFormat::stl_binary;
  }
  // First word of the first line that is not blank or a comment.
  std::size_t i = 0;
  for (;;) {
    while (i < data.size() && (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')) ++i;
    if (i < data.size() && data[i] == '#') {
      const std::size_t end = data.find('\n', i);
      if (end == std::string_view::npos) return std::nullopt;
      i = end + 1;
      continue;
    }
    break;
  }
  std::size_t j = i;
  while (j < data.size() && data[j] != ' ' && data[j] != '\t' && data[j] != '\r' && data[j] != '\n') ++j;
  const std::string_view word = data.substr(i, j - i);
  if (word.ends_with("OFF") && word.size() <= 7) return MeshFormat::off;
  if (word == "solid") return MeshFormat::stl_ascii;
  if (word == "v" || word == "vn" || word == "vt" || word == "o" || word == "g" || word == "mtllib" || word == "f") {
    return MeshFormat::obj;
  }
  return std::nullopt;
}

}  // namespace

std::optional<MeshFormat> format_from_extension(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".ply") return MeshFormat::ply_ascii;
  if (ext == ".stl") return MeshFormat::stl_binary;
  return std::nullopt;
}

PolygonSoup read_mesh_buffer(std::string_view data, MeshFormat format, std::string source) {
  switch (format) {
    case MeshFormat::obj: return detail::read_obj(data, std::move(source));
    case MeshFormat::off: return detail::read_off(data, std::move(source));
    case MeshFormat::ply_ascii:
    case MeshFormat::ply_binary_le:
    case MeshFormat::ply_binary_be: return detail::read_ply(data, std::move(source));
    case MeshFormat::stl_ascii:
    case MeshFormat::stl_binary: return detail::read_stl(data, std::move(source));
    case MeshFormat::generated: break;
  }
  throw InvalidInputError(source + ": cannot read a mesh of format '" + format_name(format) + "'");
}

PolygonSoup read_mesh(const fs::path& path, const ReadOptions& options) {
  const std::string name = path.string();
  const std::string data = load_file(path);
  if (data.empty()) throw InvalidInputError(name + ": file is empty");
  std::optional<MeshFormat> format = options.format;
  if (!format) format = format_from_extension(path);
  if (!format) format = sniff_format(data);
  if (!format) throw InvalidInputError(name + ": unknown mesh format (expected .obj, .off, .ply or .stl)");
  return read_mesh_buffer(data, *format, name);
}

}  // namespace meshfit
