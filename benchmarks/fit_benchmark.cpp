// Fitting: least-squares assembly + solve, parameter correction, and the whole fit, on one patch
// sampled from z = 0.3 sin(3x) cos(2y) over [0,1]^2 with noise 1e-4 (the one-patch target's shape),
// 10 x 10 cubic control points, for growing point counts (grid of (m+1)^2 vertices).

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <tbb/parallel_for.h>

#include "../tests/fit/fit_test_meshes.h"
#include "../tests/fit/grid_laplacian.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/fit/multilevel_solver.h"

namespace {

using namespace meshfit;

struct OnePatch {
  SurfaceMesh mesh;
  FitInput input;
};

//! z = 0.3 sin(3x) cos(2y) + uniform noise in [-1e-4, 1e-4] over [0,1]^2 as (m+1)^2 vertices, split
//! along grid lines into k by k quad patches (k divides m).
OnePatch noisy_wave(int m, int k = 1) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1e-4, 1e-4);
  test::TestNetwork net = test::grid_network(m, m, k, k, [&](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y) + noise(rng); });
  return {std::move(net.mesh), std::move(net.input)};
}

//! The report's numbers as counters.
void report_counters(benchmark::State& state, const FitReport& r) {
  state.counters["points"] = static_cast<double>(r.n_points);
  state.counters["rms"] = r.rms_distance;
  state.counters["max"] = r.max_distance;
  state.counters["corrections"] = r.corrections;
  state.counters["param_ms"] = 1e3 * r.seconds.parametrization;
  state.counters["assembly_ms"] = 1e3 * r.seconds.assembly;
  state.counters["solve_ms"] = 1e3 * r.seconds.solve;
  state.counters["projection_ms"] = 1e3 * r.seconds.projection;
}

constexpr int n_control = 10;

void BM_fit_assembly_solve(benchmark::State& state) {
  const OnePatch p = noisy_wave(static_cast<int>(state.range(0)));
  const std::vector<PatchParametrization> params{parametrize_patch(p.mesh, p.input, 0)};
  const FitPoints pts = make_fit_points(p.mesh, p.input, params, number_control_points(p.input, n_control, 3), 2.0);
  PatchFitter fitter(number_control_points(p.input, n_control, 3), pts, 1e-5);
  for (auto _ : state) benchmark::DoNotOptimize(fitter.solve(pts));
  state.counters["points"] = static_cast<double>(pts.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(pts.size()));
}
BENCHMARK(BM_fit_assembly_solve)->Arg(50)->Arg(100)->Arg(141)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_fit_parameter_correction(benchmark::State& state) {
  // One projection pass of every patch point onto the fitted surface, warm-started.
  const OnePatch p = noisy_wave(static_cast<int>(state.range(0)));
  const FitResult fit = fit_patches(p.mesh, p.input, {.control_points = n_control, .max_corrections = 0});
  const std::vector<PatchParametrization> params{parametrize_patch(p.mesh, p.input, 0)};
  const FitPoints pts = make_fit_points(p.mesh, p.input, params, number_control_points(p.input, n_control, 3), 2.0);
  std::vector<Vec2> uv(pts.patch_uv.size());
  const BSplineSurface& s = fit.network.patches[0];
  for (auto _ : state) {
    tbb::parallel_for(std::size_t{0}, uv.size(), [&](std::size_t k) {
      const SurfaceClosestPoint cp = refine_closest_point(s, pts.patch_positions[k], pts.patch_uv[k].x(), pts.patch_uv[k].y());
      uv[k] = Vec2(cp.u, cp.v);
    });
    benchmark::DoNotOptimize(uv.data());
  }
  state.counters["points"] = static_cast<double>(uv.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(uv.size()));
}
BENCHMARK(BM_fit_parameter_correction)->Arg(50)->Arg(100)->Arg(141)->Arg(200)->Unit(benchmark::kMillisecond);

// Initial parameters alone: one patch of (m+1)^2 vertices; range(1) is the parametrization
// (0 coons, 1 harmonic).
void BM_parametrize(benchmark::State& state) {
  const OnePatch p = noisy_wave(static_cast<int>(state.range(0)));
  const ParametrizeOptions options{.method = static_cast<Parametrization>(state.range(1))};
  PatchParametrization last;
  for (auto _ : state) last = parametrize_patch(p.mesh, p.input, 0, options);
  state.counters["vertices"] = static_cast<double>(last.disk.vertices.size());
  state.counters["flipped"] = static_cast<double>(last.flipped_faces);
}
BENCHMARK(BM_parametrize)->ArgsProduct({{141}, {0, 1}})->ArgNames({"m", "param"})->Unit(benchmark::kMillisecond);

// The map's solve alone, its hierarchy built once: a k x k grid M-matrix (the mean-value matrix's
// sparsity; the one-patch target's patch has 140 x 140 interior vertices) with smooth solutions, both columns
// from the nested start to 1e-5 as the map solves them.
void BM_multilevel_solve(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const MultilevelSolver::Matrix a = test::grid_laplacian(k, 6, 0.3);
  const Eigen::MatrixX2d b = a * test::smooth_grid_solution(k);
  const MultilevelSolver solver(a);
  Eigen::MatrixX2d x(a.rows(), 2);
  bool ok = true;
  for (auto _ : state) {
    ok = solver.solve(b, x, 1e-5, MultilevelSolver::Start::nested) && ok;
    benchmark::DoNotOptimize(x.data());
  }
  if (!ok) state.SkipWithError("the solve did not meet its tolerance");
  state.counters["iterations"] = solver.last_iterations();
  state.counters["levels"] = solver.levels();
}
BENCHMARK(BM_multilevel_solve)->Arg(140)->ArgName("k")->Unit(benchmark::kMillisecond);

// The benchmark: the whole fit with exactly 5 parameter corrections (min_improvement 0), on
// a grid of (m+1)^2 vertices whose four boundary corners are its only patch's corners; range(1)
// is the parametrization (0 coons, 1 harmonic, 2 auto).
void BM_fit_patches(benchmark::State& state) {
  const OnePatch p = noisy_wave(static_cast<int>(state.range(0)));
  const auto method = static_cast<Parametrization>(state.range(1));
  if (p.input.n_patches() != 1 || p.input.n_curves() != 4) {
    state.SkipWithError("the grid is not one quad patch bounded by its four sides");
    return;
  }
  const FitOptions options{.control_points = n_control, .parametrization = method, .max_corrections = 5, .min_improvement = 0.0};
  FitReport last;
  for (auto _ : state) last = fit_patches(p.mesh, p.input, options).report;
  state.SetLabel(parametrization_name(last.patches[0].parametrization));
  report_counters(state, last);
}
BENCHMARK(BM_fit_patches)
    ->ArgsProduct({{50, 100, 141, 200}, {0, 1, 2}})
    ->ArgNames({"m", "param"})
    ->Unit(benchmark::kMillisecond);

// Scaling to many patches: (m+1)^2 points as k by k patches (k^2 patches of about (m/k)^2
// points each), 10 x 10 control points each, default options (harmonic, corrections until the
// RMS gains less than 0.1 %).
void BM_fit_network(benchmark::State& state) {
  const OnePatch p = noisy_wave(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const FitOptions options{.control_points = n_control};
  FitReport last;
  for (auto _ : state) last = fit_patches(p.mesh, p.input, options).report;
  report_counters(state, last);
  state.counters["patches"] = static_cast<double>(last.patches.size());
  state.counters["unknowns"] = static_cast<double>(last.n_unknowns);
}
BENCHMARK(BM_fit_network)
    ->Args({300, 10})
    ->Args({1000, 25})
    ->ArgNames({"m", "k"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
