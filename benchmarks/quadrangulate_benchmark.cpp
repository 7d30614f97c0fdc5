// quadrangulate (paper §2.4, automatic all-quad layouts) on the automatic layout of a corpus mesh
// and of the Loop-subdivided bunny (up to 1.2M faces). The layout is built once; each iteration
// quadrangulates a copy (merge, split, one cut for the routes, and the final validation's cut).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>

#include "benchmark_meshes.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/read_mesh.h"

namespace {

using namespace meshfit;

const PatchLayout& cached_layout(const std::string& key, const SurfaceMesh& mesh) {
  static std::map<std::string, PatchLayout> layouts;
  auto it = layouts.find(key);
  if (it == layouts.end()) {
    // Not owning: the cached mesh outlives the process's benchmarks. The layout may refine the mesh.
    const std::shared_ptr<const SurfaceMesh> ptr(std::shared_ptr<const SurfaceMesh>(), &mesh);
    it = layouts.emplace(key, segment_layout(ptr).rough.layout).first;
  }
  return it->second;
}

// With merge = false every triangle is split, which exercises the routing inside patches.
void run(benchmark::State& state, const std::string& key, const SurfaceMesh& mesh, bool merge) {
  const PatchLayout& layout = cached_layout(key, mesh);
  QuadrangulateReport r;
  QuadrangulateOptions options;
  options.merge = merge;
  for (auto _ : state) {
    PatchLayout copy = layout;
    r = quadrangulate(copy, options);
    benchmark::DoNotOptimize(copy.patches().data());
  }
  state.counters["faces"] = static_cast<double>(layout.base().n_faces());
  state.counters["triangles"] = static_cast<double>(r.triangles_before);
  state.counters["split"] = static_cast<double>(r.triangles_split);
  state.counters["quads"] = static_cast<double>(r.quads_after);
}

void BM_Quadrangulate_SubdividedBunny(benchmark::State& state) {
  const int iterations = static_cast<int>(state.range(0));
  const SurfaceMesh* mesh = bench::subdivided_bunny(iterations);
  if (!mesh) {
    state.SkipWithError("dev corpus missing: run scripts/setup");
    return;
  }
  run(state, "bunny" + std::to_string(iterations), *mesh, state.range(1) != 0);
}
BENCHMARK(BM_Quadrangulate_SubdividedBunny)->ArgsProduct({{0, 1, 2}, {1, 0}})->ArgNames({"subdivisions", "merge"})->Unit(benchmark::kMillisecond);

// bones: the corpus mesh whose layout has triangles left over after the matching.
void BM_Quadrangulate_Bones(benchmark::State& state) {
  const std::filesystem::path file = std::filesystem::path(MESHFIT_CORPUS_DIR) / "bones.off";
  if (!std::filesystem::exists(file)) {
    state.SkipWithError("dev corpus missing: run scripts/setup");
    return;
  }
  const SurfaceMesh& mesh = bench::cached("bones", [&] { return build_mesh_or_throw(read_mesh(file)).mesh; });
  run(state, "bones", mesh, state.range(0) != 0);
}
BENCHMARK(BM_Quadrangulate_Bones)->Arg(1)->Arg(0)->ArgName("merge")->Unit(benchmark::kMillisecond);

}  // namespace
