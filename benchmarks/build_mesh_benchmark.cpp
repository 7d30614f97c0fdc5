// Soup -> checked SurfaceMesh, on grids of growing size (2·n² faces).

#include <benchmark/benchmark.h>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"

namespace {

void BM_BuildMesh_Grid(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const meshfit::PolygonSoup soup = meshfit::shapes::height_field(n, n, [](double x, double y) { return x * y; });
  for (auto _ : state) {
    auto r = meshfit::build_mesh(soup);
    benchmark::DoNotOptimize(r.mesh.n_edges());
  }
  state.counters["faces"] = static_cast<double>(soup.n_faces());
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(soup.n_faces()));
}
BENCHMARK(BM_BuildMesh_Grid)->Arg(100)->Arg(316)->Arg(708)->Unit(benchmark::kMillisecond);

}  // namespace
