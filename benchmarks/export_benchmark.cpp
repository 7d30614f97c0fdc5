// Export: B-rep building (build_brep + BRepCheck via summarize_shape) and STEP / IGES writing, on a
// fitted P x P grid of patches over z = 0.2 sin(4x) cos(3y) (4 x 4 mesh cells per patch, 6 x 6 cubic
// control points per patch), for growing P; plus the per-vertex deviation.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include <unistd.h>

#include "fit_test_meshes.h"
#include "meshfit/export/build_brep.h"
#include "meshfit/fit/deviation.h"
#include "meshfit/export/write_cad.h"

namespace {

using namespace meshfit;

struct Fitted {
  test::TestNetwork net;
  PatchNetwork network;
};

const Fitted& grid_of_patches(int p) {
  static std::map<int, std::unique_ptr<Fitted>> cache;
  auto& slot = cache[p];
  if (!slot) {
    auto net = test::grid_network(4 * p, 4 * p, p, p, [](double x, double y) { return 0.2 * std::sin(4 * x) * std::cos(3 * y); });
    FitResult fit = fit_patches(net.mesh, net.input, {.control_points = 6, .max_corrections = 2});
    slot = std::make_unique<Fitted>(Fitted{std::move(net), std::move(fit.network)});
  }
  return *slot;
}

std::filesystem::path scratch(const char* name) {
  return std::filesystem::temp_directory_path() / ("meshfit_export_bench_" + std::to_string(::getpid()) + name);
}

void BM_BuildBrep(benchmark::State& state) {
  const Fitted& f = grid_of_patches(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const BrepShape shape = build_brep(f.network, f.net.input.patch_sides);
    benchmark::DoNotOptimize(&shape);
  }
  state.counters["patches"] = static_cast<double>(f.network.patches.size());
}
BENCHMARK(BM_BuildBrep)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

void BM_BuildAndCheckBrep(benchmark::State& state) {
  const Fitted& f = grid_of_patches(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const ShapeSummary s = summarize_shape(build_brep(f.network, f.net.input.patch_sides));
    if (!s.valid) state.SkipWithError(s.check_message.c_str());
  }
  state.counters["patches"] = static_cast<double>(f.network.patches.size());
}
BENCHMARK(BM_BuildAndCheckBrep)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

//! The export as `meshfit fit -o x.step` does it: build, check, write.
void BM_ExportStep(benchmark::State& state) {
  const Fitted& f = grid_of_patches(static_cast<int>(state.range(0)));
  const auto path = scratch(".step");
  for (auto _ : state) {
    const BrepShape shape = build_brep(f.network, f.net.input.patch_sides);
    if (!summarize_shape(shape).valid) state.SkipWithError("invalid shape");
    write_step(path, shape);
  }
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  state.counters["patches"] = static_cast<double>(f.network.patches.size());
  std::filesystem::remove(path);
}
BENCHMARK(BM_ExportStep)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

void BM_WriteIges(benchmark::State& state) {
  const Fitted& f = grid_of_patches(static_cast<int>(state.range(0)));
  const auto path = scratch(".iges");
  const BrepShape shape = build_brep(f.network, f.net.input.patch_sides);
  for (auto _ : state) write_iges(path, shape);
  state.counters["patches"] = static_cast<double>(f.network.patches.size());
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteIges)->Arg(16)->Unit(benchmark::kMillisecond);

void BM_VertexDeviation(benchmark::State& state) {
  const Fitted& f = grid_of_patches(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(vertex_deviation(f.net.mesh, f.net.input, f.network));
  state.counters["vertices"] = static_cast<double>(f.net.mesh.n_vertices());
}
BENCHMARK(BM_VertexDeviation)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

}  // namespace
