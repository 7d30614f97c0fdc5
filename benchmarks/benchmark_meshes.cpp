#include "benchmark_meshes.h"

#include <cstdlib>
#include <map>
#include <system_error>

#include "loop_subdivide.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/read_mesh.h"
#include "meshfit/mesh/write_mesh.h"

namespace meshfit::bench {

const SurfaceMesh& cached(const std::string& key, const std::function<SurfaceMesh()>& make) {
  static std::map<std::string, SurfaceMesh> cache;
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, make()).first;
  return it->second;
}

std::filesystem::path scaling_cache_dir() {
  if (const char* dir = std::getenv("MESHFIT_SCALING_CACHE"); dir && *dir) return dir;
  const char* home = std::getenv("HOME");
  return std::filesystem::path(home ? home : "/tmp") / ".cache" / "meshfit" / "scaling";
}

const SurfaceMesh* subdivided_corpus_mesh(const std::string& name, int iterations) {
  const std::filesystem::path corpus = std::filesystem::path(MESHFIT_CORPUS_DIR) / name;
  if (!std::filesystem::exists(corpus)) return nullptr;
  return &cached(name + "/loop" + std::to_string(iterations), [&] {
    if (iterations == 0) return build_mesh_or_throw(read_mesh(corpus)).mesh;
    // Binary PLY stores the doubles exactly: the mesh read back is the subdivided one.
    const std::filesystem::path file =
        scaling_cache_dir() / (corpus.stem().string() + "_loop" + std::to_string(iterations) + ".ply");
    if (std::filesystem::exists(file)) return build_mesh_or_throw(read_mesh(file)).mesh;
    SurfaceMesh mesh = loop_subdivide(build_mesh_or_throw(read_mesh(corpus)).mesh, iterations);
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    if (!ec) write_mesh(file, to_soup(mesh, file.string()));
    return mesh;
  });
}

const SurfaceMesh* subdivided_bunny(int iterations) { return subdivided_corpus_mesh("bunny00.off", iterations); }

}  // namespace meshfit::bench
