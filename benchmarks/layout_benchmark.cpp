// The whole automatic segmentation (paper §2.1–2.3): tiles, curves, smoothing, and cutting the
// mesh along the curves, on meshes of growing size up to a Loop-subdivided corpus mesh of 1.2M faces;
// and the same with a progress callback (SegmentLayoutOptions::progress), to measure its cost.

#include <benchmark/benchmark.h>

#include <memory>

#include "benchmark_meshes.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"

namespace {

using namespace meshfit;

void run(benchmark::State& state, const SurfaceMesh& mesh, bool with_progress = false) {
  // Not owning: the cached mesh outlives the run.
  const std::shared_ptr<const SurfaceMesh> ptr(std::shared_ptr<const SurfaceMesh>(), &mesh);
  std::size_t patches = 0, cut_faces = 0, reports = 0;
  double last = 0;
  SegmentLayoutOptions options;
  if (with_progress) options.progress = [&](double f) { ++reports, last = f; };
  for (auto _ : state) {
    const SegmentedLayout s = segment_layout(ptr, options);
    const CutLayout cut = s.rough.layout.cut();
    patches = s.rough.layout.n_alive_patches();
    cut_faces = cut.mesh.n_faces();
    benchmark::DoNotOptimize(cut.face_patch.data());
  }
  state.counters["faces"] = static_cast<double>(mesh.n_faces());
  state.counters["patches"] = static_cast<double>(patches);
  state.counters["cut_faces"] = static_cast<double>(cut_faces);
  if (with_progress) state.counters["reports"] = static_cast<double>(reports) / static_cast<double>(state.iterations());
  benchmark::DoNotOptimize(last);
}

void BM_SegmentLayout_Icosphere(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  run(state, bench::cached("ico" + std::to_string(level), [&] { return build_mesh_or_throw(shapes::icosphere(level)).mesh; }));
}
BENCHMARK(BM_SegmentLayout_Icosphere)->DenseRange(4, 8, 2)->Unit(benchmark::kMillisecond);

void BM_SegmentLayout_SubdividedBunny(benchmark::State& state) {
  const SurfaceMesh* mesh = bench::subdivided_bunny(static_cast<int>(state.range(0)));
  if (!mesh) {
    state.SkipWithError("dev corpus missing: run scripts/setup");
    return;
  }
  run(state, *mesh, state.range(1) != 0);
}
// Args: Loop subdivision level, progress callback (0: none, 1: counting the reports).
BENCHMARK(BM_SegmentLayout_SubdividedBunny)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace
