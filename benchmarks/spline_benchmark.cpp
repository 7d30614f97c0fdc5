// Spline hot paths: basis evaluation, surface points and derivatives, closest-point queries,
// on the fitting benchmark's shape (z = 0.3 sin(3x) cos(2y) over [0,1]^2, 10 x 10 cubic net).

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "meshfit/spline/basis.h"
#include "meshfit/spline/bspline_surface.h"
#include "meshfit/spline/knot_vector.h"

namespace {

using meshfit::Vec3;

constexpr int n_control = 10;
constexpr int degree = 3;

double height(double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); }

meshfit::BSplineSurface wave_surface() {
  const std::vector<double> knots = meshfit::clamped_uniform_knots(degree, n_control);
  const std::vector<double> g = meshfit::greville_abscissae(knots, degree);
  std::vector<Vec3> cp;
  for (double x : g)
    for (double y : g) cp.emplace_back(x, y, height(x, y));
  return meshfit::BSplineSurface::clamped_uniform(degree, n_control, n_control, cp);
}

std::vector<double> random_parameters(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> t(0.0, 1.0);
  std::vector<double> u(n);
  for (double& x : u) x = t(rng);
  return u;
}

void BM_BasisFunctions(benchmark::State& state) {
  const std::vector<double> knots = meshfit::clamped_uniform_knots(degree, n_control);
  const std::vector<double> us = random_parameters(4096, 1);
  std::array<double, degree + 1> values;
  for (auto _ : state) {
    for (double u : us) {
      const int span = meshfit::find_span(knots, degree, u);
      meshfit::basis_functions(knots, degree, span, u, values);
      benchmark::DoNotOptimize(values);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(us.size()));
}
BENCHMARK(BM_BasisFunctions);

void BM_BasisDerivatives(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  const std::vector<double> knots = meshfit::clamped_uniform_knots(degree, n_control);
  const std::vector<double> us = random_parameters(4096, 2);
  std::array<double, (degree + 1) * (degree + 1)> ders;
  for (auto _ : state) {
    for (double u : us) {
      const int span = meshfit::find_span(knots, degree, u);
      meshfit::basis_derivatives(knots, degree, span, u, order, ders);
      benchmark::DoNotOptimize(ders);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(us.size()));
}
BENCHMARK(BM_BasisDerivatives)->Arg(1)->Arg(2);

void BM_SurfaceEvaluate(benchmark::State& state) {
  const meshfit::BSplineSurface s = wave_surface();
  const std::vector<double> us = random_parameters(4096, 3);
  const std::vector<double> vs = random_parameters(4096, 4);
  for (auto _ : state) {
    for (std::size_t k = 0; k < us.size(); ++k) benchmark::DoNotOptimize(s.evaluate(us[k], vs[k]));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(us.size()));
}
BENCHMARK(BM_SurfaceEvaluate);

void BM_SurfaceSecondDerivatives(benchmark::State& state) {
  const meshfit::BSplineSurface s = wave_surface();
  const std::vector<double> us = random_parameters(4096, 5);
  const std::vector<double> vs = random_parameters(4096, 6);
  for (auto _ : state) {
    for (std::size_t k = 0; k < us.size(); ++k) benchmark::DoNotOptimize(s.evaluate_derivatives(us[k], vs[k]));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(us.size()));
}
BENCHMARK(BM_SurfaceSecondDerivatives);

// Query points like the fitting's data: on the height field plus noise 1e-4.
std::vector<Vec3> queries(std::size_t n, std::vector<double>* us = nullptr, std::vector<double>* vs = nullptr) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> t(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1e-4);
  std::vector<Vec3> q;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = t(rng);
    const double y = t(rng);
    q.emplace_back(x, y, height(x, y) + noise(rng));
    if (us) us->push_back(x);
    if (vs) vs->push_back(y);
  }
  return q;
}

// Full query: grid search over the cached samples, then Newton from the best local minima.
void BM_SurfaceClosestPoint(benchmark::State& state) {
  const meshfit::BSplineSurface s = wave_surface();
  const meshfit::SurfaceProjector projector(s);
  const std::vector<Vec3> q = queries(1024);
  for (auto _ : state) {
    for (const Vec3& p : q) benchmark::DoNotOptimize(projector.closest_point(p));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(q.size()));
}
BENCHMARK(BM_SurfaceClosestPoint);

// Parameter correction: Newton from a start near the answer (the previous parameters).
void BM_SurfaceRefineClosestPoint(benchmark::State& state) {
  const meshfit::BSplineSurface s = wave_surface();
  std::vector<double> us;
  std::vector<double> vs;
  const std::vector<Vec3> q = queries(4096, &us, &vs);
  for (auto _ : state) {
    for (std::size_t k = 0; k < q.size(); ++k)
      benchmark::DoNotOptimize(meshfit::refine_closest_point(s, q[k], us[k] + 0.01, vs[k] - 0.01));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(q.size()));
}
BENCHMARK(BM_SurfaceRefineClosestPoint);

}  // namespace
