#include "meshfit/mesh/write_mesh.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "meshfit/core/atomic_file.h"
#include "meshfit/core/error.h"
#include "meshfit/mesh/read_mesh.h"

namespace meshfit {
namespace fs = std::filesystem;

namespace {

// Appends text and numbers to one buffer: the file is built in memory, then written whole.
class Out {
 public:
  Out& operator<<(std::string_view s) {
    buf_.append(s);
    return *this;
  }
  Out& operator<<(char c) {
    buf_.push_back(c);
    return *this;
  }
  // Shortest text that reads back to the same double (or float).
  template <class T>
  Out& number(T v) {
    char tmp[64];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
    return *this;
  }
  template <class T>
  void binary(T v, bool big_endian) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big)) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    }
    buf_.append(bytes, sizeof(T));
  }
  std::string& str() { return buf_; }

 private:
  std::string buf_;
};

void check_soup(const fs::path& path, const PolygonSoup& soup, const MeshAttributes& a) {
  const std::string name = path.string();
  if (soup.n_vertices() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw InvalidInputError(name + ": too many vertices to write (" + std::to_string(soup.n_vertices()) + ")");
  }
  const auto n_v = static_cast<std::int64_t>(soup.n_vertices());
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    for (const std::int64_t i : soup.face(f)) {
      if (i < 0 || i >= n_v) {
        throw InvalidInputError(name + ": cannot write " + soup.where(f) + ": vertex index " + std::to_string(i) +
                                " is out of range (" + std::to_string(n_v) + " vertices)");
      }
    }
  }
  auto check_size = [&](std::size_t size, std::size_t expected, const std::string& what) {
    if (size != expected) {
      throw InvalidInputError(name + ": " + what + " has " + std::to_string(size) + " values for " +
                              std::to_string(expected) + " elements");
    }
  };
  // Colours are optional (empty), named properties are not.
  if (!a.vertex_colors.empty()) check_size(a.vertex_colors.size(), soup.n_vertices(), "vertex_colors");
  if (!a.face_colors.empty()) check_size(a.face_colors.size(), soup.n_faces(), "face_colors");
  auto check_name = [&](const std::string& n) {
    if (n.empty() || n.find_first_of(" \t\r\n") != std::string::npos) {
      throw InvalidInputError(name + ": bad PLY property name '" + n + "'");
    }
  };
  for (const auto& [n, values] : a.face_ints) {
    check_name(n);
    check_size(values.size(), soup.n_faces(), "face property '" + n + "'");
  }
  for (const auto& [n, values] : a.vertex_doubles) {
    check_name(n);
    check_size(values.size(), soup.n_vertices(), "vertex property '" + n + "'");
  }
}

std::string write_obj(const PolygonSoup& soup) {
  Out o;
  o << "# meshfit\n";
  for (const Vec3& p : soup.positions) {
    o << "v ";
    o.number(p.x()) << ' ';
    o.number(p.y()) << ' ';
    o.number(p.z()) << '\n';
  }
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    o << 'f';
    for (const std::int64_t i : soup.face(f)) o << ' ', o.number(i + 1);
    o << '\n';
  }
  return std::move(o.str());
}

std::string write_off(const PolygonSoup& soup) {
  Out o;
  o << "OFF\n";
  o.number(soup.n_vertices()) << ' ';
  o.number(soup.n_faces()) << " 0\n";
  for (const Vec3& p : soup.positions) {
    o.number(p.x()) << ' ';
    o.number(p.y()) << ' ';
    o.number(p.z()) << '\n';
  }
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    o.number(soup.face(f).size());
    for (const std::int64_t i : soup.face(f)) o << ' ', o.number(i);
    o << '\n';
  }
  return std::move(o.str());
}

std::string write_ply(const PolygonSoup& soup, const MeshAttributes& a, MeshFormat format) {
  const bool ascii = format == MeshFormat::ply_ascii;
  const bool big = format == MeshFormat::ply_binary_be;
  std::size_t max_face = 0;
  for (std::size_t f = 0; f < soup.n_faces(); ++f) max_face = std::max(max_face, soup.face(f).size());
  const bool uchar_count = max_face <= 255;

  Out o;
  o << "ply\nformat "
    << (ascii ? "ascii" : big ? "binary_big_endian" : "binary_little_endian") << " 1.0\ncomment meshfit\n";
  o << "element vertex ";
  o.number(soup.n_vertices()) << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (!a.vertex_colors.empty()) o << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  for (const auto& [name, values] : a.vertex_doubles) o << "property double " << name << '\n';
  o << "element face ";
  o.number(soup.n_faces()) << "\nproperty list " << (uchar_count ? "uchar" : "uint") << " int vertex_indices\n";
  if (!a.face_colors.empty()) o << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  for (const auto& [name, values] : a.face_ints) o << "property int " << name << '\n';
  o << "end_header\n";

  for (std::size_t v = 0; v < soup.n_vertices(); ++v) {
    const Vec3& p = soup.positions[v];
    if (ascii) {
      o.number(p.x()) << ' ';
      o.number(p.y()) << ' ';
      o.number(p.z());
      if (!a.vertex_colors.empty()) {
        for (const std::uint8_t c : a.vertex_colors[v]) o << ' ', o.number(int{c});
      }
      for (const auto& [name, values] : a.vertex_doubles) o << ' ', o.number(values[v]);
      o << '\n';
    } else {
      for (int k = 0; k < 3; ++k) o.binary(p[k], big);
      if (!a.vertex_colors.empty()) {
        for (const std::uint8_t c : a.vertex_colors[v]) o.binary(c, big);
      }
      for (const auto& [name, values] : a.vertex_doubles) o.binary(values[v], big);
    }
  }
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    const auto face = soup.face(f);
    if (ascii) {
      o.number(face.size());
      for (const std::int64_t i : face) o << ' ', o.number(i);
      if (!a.face_colors.empty()) {
        for (const std::uint8_t c : a.face_colors[f]) o << ' ', o.number(int{c});
      }
      for (const auto& [name, values] : a.face_ints) o << ' ', o.number(values[f]);
      o << '\n';
    } else {
      if (uchar_count) {
        o.binary(static_cast<std::uint8_t>(face.size()), big);
      } else {
        o.binary(static_cast<std::uint32_t>(face.size()), big);
      }
      for (const std::int64_t i : face) o.binary(static_cast<std::int32_t>(i), big);
      if (!a.face_colors.empty()) {
        for (const std::uint8_t c : a.face_colors[f]) o.binary(c, big);
      }
      for (const auto& [name, values] : a.face_ints) o.binary(values[f], big);
    }
  }
  return std::move(o.str());
}

// Calls fn(a, b, c) for every triangle of a fan triangulation of each face.
template <class Fn>
void for_each_triangle(const PolygonSoup& soup, Fn&& fn) {
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    const auto face = soup.face(f);
    for (std::size_t k = 1; k + 1 < face.size(); ++k) {
      fn(soup.positions[face[0]], soup.positions[face[k]], soup.positions[face[k + 1]]);
    }
  }
}

Eigen::Vector3f triangle_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0 && std::isfinite(len) ? Eigen::Vector3f((n / len).cast<float>()) : Eigen::Vector3f::Zero();
}

std::string write_stl(const fs::path& path, const PolygonSoup& soup, bool binary) {
  std::uint64_t n_triangles = 0;
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    if (soup.face(f).size() < 3) {
      throw InvalidInputError(path.string() + ": cannot write " + soup.where(f) + " to STL: it has fewer than 3 vertices");
    }
    n_triangles += soup.face(f).size() - 2;
  }
  Out o;
  if (binary) {
    if (n_triangles > std::numeric_limits<std::uint32_t>::max()) {
      throw InvalidInputError(path.string() + ": too many triangles for a binary STL file");
    }
    // The 80-byte header must not start with "solid", or readers may take the file for ASCII.
    std::string header = "binary STL written by meshfit";
    header.resize(80, ' ');
    o << header;
    o.binary(static_cast<std::uint32_t>(n_triangles), false);
    o.str().reserve(84 + 50 * n_triangles);
    for_each_triangle(soup, [&](const Vec3& a, const Vec3& b, const Vec3& c) {
      const Eigen::Vector3f n = triangle_normal(a, b, c);
      for (int k = 0; k < 3; ++k) o.binary(n[k], false);
      for (const Vec3* p : {&a, &b, &c}) {
        for (int k = 0; k < 3; ++k) o.binary(static_cast<float>((*p)[k]), false);
      }
      o.binary(std::uint16_t{0}, false);
    });
    return std::move(o.str());
  }
  o << "solid meshfit\n";
  for_each_triangle(soup, [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const Eigen::Vector3f n = triangle_normal(a, b, c);
    o << "  facet normal ";
    o.number(n.x()) << ' ';
    o.number(n.y()) << ' ';
    o.number(n.z()) << "\n    outer loop\n";
    for (const Vec3* p : {&a, &b, &c}) {
      o << "      vertex ";
      o.number(static_cast<float>(p->x())) << ' ';
      o.number(static_cast<float>(p->y())) << ' ';
      o.number(static_cast<float>(p->z())) << '\n';
    }
    o << "    endloop\n  endfacet\n";
  });
  o << "endsolid meshfit\n";
  return std::move(o.str());
}

}  // namespace

void write_mesh(const fs::path& path, const PolygonSoup& soup, const WriteOptions& options,
                const MeshAttributes& attributes) {
  std::optional<MeshFormat> format = options.format;
  if (!format) {
    format = format_from_extension(path);
    if (format == MeshFormat::ply_ascii) format = MeshFormat::ply_binary_le;
  }
  if (!format || *format == MeshFormat::generated) {
    throw InvalidInputError(path.string() + ": unknown mesh format (expected .obj, .off, .ply or .stl)");
  }
  check_soup(path, soup, attributes);
  std::string content;
  switch (*format) {
    case MeshFormat::obj: content = write_obj(soup); break;
    case MeshFormat::off: content = write_off(soup); break;
    case MeshFormat::ply_ascii:
    case MeshFormat::ply_binary_le:
    case MeshFormat::ply_binary_be: content = write_ply(soup, attributes, *format); break;
    case MeshFormat::stl_ascii: content = write_stl(path, soup, false); break;
    case MeshFormat::stl_binary: content = write_stl(path, soup, true); break;
    case MeshFormat::generated: break;
  }
  write_file_atomically(path, content);
}

void write_polylines_obj(const fs::path& path, const std::vector<std::vector<Vec3>>& polylines,
                         const std::vector<std::string>& names) {
  Out out;
  out << "# meshfit polylines\n";
  std::size_t base = 1;
  for (std::size_t k = 0; k < polylines.size(); ++k) {
    if (k < names.size()) out << "o " << names[k] << '\n';
    for (const Vec3& p : polylines[k]) {
      out << "v ";
      out.number(p.x()) << ' ';
      out.number(p.y()) << ' ';
      out.number(p.z()) << '\n';
    }
    if (polylines[k].size() >= 2) {
      out << 'l';
      for (std::size_t i = 0; i < polylines[k].size(); ++i) out << ' ' << std::to_string(base + i);
      out << '\n';
    }
    base += polylines[k].size();
  }
  write_file_atomically(path, out.str());
}

}  // namespace meshfit
