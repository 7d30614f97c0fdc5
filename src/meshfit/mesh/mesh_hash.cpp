#include "meshfit/mesh/mesh_hash.h"

#include <bit>

#include "meshfit/core/fnv1a.h"

namespace meshfit {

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

std::string mesh_hash(const SurfaceMesh& mesh) { return hex16(mesh_hash_value(mesh)); }

}  // namespace meshfit
