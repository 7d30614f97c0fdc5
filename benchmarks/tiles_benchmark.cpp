// Tile growth (grow_tiles, paper §2.2) on meshes of growing size: icospheres, tori, and a
// Loop-subdivided dev-corpus mesh with more than a million faces.

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "loop_subdivide.h"
#include "benchmark_meshes.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/read_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/segmentation/grow_tiles.h"

namespace {

using namespace meshfit;

void run(benchmark::State& state, const SurfaceMesh& mesh) {
  std::size_t tiles = 0;
  int rounds = 0;
  for (auto _ : state) {
    const TilePartition p = grow_tiles(mesh);
    tiles = p.n_tiles();
    rounds = p.rounds;
    benchmark::DoNotOptimize(p.tile_of_face.data());
  }
  const double n = static_cast<double>(mesh.n_faces());
  state.counters["faces"] = n;
  state.counters["tiles"] = static_cast<double>(tiles);
  state.counters["rounds"] = rounds;
  // Time per n·log2(n): flat when growth is n log n.
  state.counters["ns_per_nlogn"] =
      benchmark::Counter(n * std::log2(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(mesh.n_faces()));
}

using bench::cached;

void BM_GrowTiles_Icosphere(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  run(state, cached("ico" + std::to_string(level), [&] { return build_mesh_or_throw(shapes::icosphere(level)).mesh; }));
}
BENCHMARK(BM_GrowTiles_Icosphere)->DenseRange(4, 8)->Unit(benchmark::kMillisecond);

void BM_GrowTiles_Torus(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  run(state, cached("torus" + std::to_string(n), [&] { return build_mesh_or_throw(shapes::torus(3 * n, n)).mesh; }));
}
BENCHMARK(BM_GrowTiles_Torus)->Arg(32)->Arg(100)->Arg(320)->Arg(580)->Unit(benchmark::kMillisecond);

//! bunny00 (75k faces) Loop-subdivided 0 to 3 times: 75k to 4.8M faces.
void BM_GrowTiles_SubdividedBunny(benchmark::State& state) {
  const SurfaceMesh* mesh = bench::subdivided_bunny(static_cast<int>(state.range(0)));
  if (!mesh) {
    state.SkipWithError("dev corpus missing: run scripts/setup");
    return;
  }
  run(state, *mesh);
}
BENCHMARK(BM_GrowTiles_SubdividedBunny)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
