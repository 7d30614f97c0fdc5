#include "meshfit/mesh/mesh_hash.h"

#include <bit>

namespace meshfit {
namespace {

class Fnv1a {
 public:
  void add(std::uint64_t value, int n_bytes) {
    for (int i = 0; i < n_bytes; ++i) {
      h_ ^= (value >> (8 * i)) & 0xffu;
      h_ *= 0x100000001b3ull;
    }
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

}  // namespace

std::uint64_t mesh_hash_value(const SurfaceMesh& mesh) {
  Fnv1a h;
  h.add(mesh.n_vertices(), 8);
  h.add(mesh.n_faces(), 8);
  for (const Vec3& p : mesh.positions())
    for (int k = 0; k < 3; ++k) h.add(std::bit_cast<std::uint64_t>(p[k]), 8);
  for (const auto& t : mesh.triangles())
    for (const std::int32_t v : t) h.add(static_cast<std::uint32_t>(v), 4);
  return h.value();
}

std::string mesh_hash(const SurfaceMesh& mesh) {
  static constexpr char digits[] = "0123456789abcdef";
  const std::uint64_t v = mesh_hash_value(mesh);
  std::string s(16, '0');
  for (int i = 0; i < 16; ++i) s[static_cast<std::size_t>(15 - i)] = digits[(v >> (4 * i)) & 0xfu];
  return s;
}

}  // namespace meshfit
