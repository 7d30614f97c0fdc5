#include "meshfit/mesh/polygon_soup.h"

namespace meshfit {

const char* format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::obj: return "OBJ";
    case MeshFormat::off: return "OFF";
    case MeshFormat::ply_ascii: return "ASCII PLY";
    case MeshFormat::ply_binary_le: return "binary little-endian PLY";
    case MeshFormat::ply_binary_be: return "binary big-endian PLY";
    case MeshFormat::stl_ascii: return "ASCII STL";
    case MeshFormat::stl_binary: return "binary STL";
    case MeshFormat::generated: return "generated";
  }
  return "unknown";
}

void PolygonSoup::add_face(std::span<const std::int64_t> indices, std::uint64_t line) {
  face_indices.insert(face_indices.end(), indices.begin(), indices.end());
  face_offsets.push_back(face_indices.size());
  face_lines.push_back(line);
}

std::string PolygonSoup::where(std::size_t f) const {
  std::string s = "face " + std::to_string(f);
  if (f < face_lines.size() && face_lines[f] != 0) s += " (line " + std::to_string(face_lines[f]) + ")";
  return s;
}

}  // namespace meshfit
