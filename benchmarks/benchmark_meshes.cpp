#include "benchmark_meshes.h"

#include <filesystem>
#include <map>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/read_mesh.h"
#include "meshfit/mesh/subdivide.h"

namespace meshfit::bench {

const SurfaceMesh& cached(const std::string& key, const std::function<SurfaceMesh()>& make) {
  static std::map<std::string, SurfaceMesh> cache;
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, make()).first;
  return it->second;
}

const SurfaceMesh* subdivided_bunny(int iterations) {
  const std::filesystem::path corpus = std::filesystem::path(MESHFIT_CORPUS_DIR) / "bunny00.off";
  if (!std::filesystem::exists(corpus)) return nullptr;
  return &cached("bunny" + std::to_string(iterations),
                 [&] { return loop_subdivide(build_mesh_or_throw(read_mesh(corpus)).mesh, iterations); });
}

}  // namespace meshfit::bench
