#include "meshfit/fit/thin_plate.h"

#include <cmath>
#include <numbers>

#include "meshfit/fit/patch_assembly.h"
#include "meshfit/spline/basis.h"
#include "meshfit/spline/knot_vector.h"

namespace meshfit {
namespace {

//! Gauss-Legendre nodes and weights on [0,1] with m points (exact for degree 2m - 1).
void gauss_legendre(int m, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(static_cast<std::size_t>(m), 0.0);
  weights.assign(static_cast<std::size_t>(m), 0.0);
  for (int i = 0; i < m; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (m + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= m; ++k) {
        const double pk = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = pk;
      }
      if (m == 1) p1 = x, p0 = 1.0;
      dp = m * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    nodes[static_cast<std::size_t>(i)] = 0.5 * (1 - x);
    weights[static_cast<std::size_t>(i)] = 1.0 / ((1 - x * x) * dp * dp);  // 2 / ((1-x^2) P'^2), halved for [0,1]
  }
}

}  // namespace

std::array<std::vector<double>, 3> basis_gram_matrices(int degree, int n) {
  const std::vector<double> knots = clamped_uniform_knots(degree, n);
  std::array<std::vector<double>, 3> gram;
  for (auto& g : gram) g.assign(static_cast<std::size_t>(n * n), 0.0);
  std::vector<double> nodes, weights;
  gauss_legendre(degree + 1, nodes, weights);
  const int p1 = degree + 1;
  std::vector<double> ders(static_cast<std::size_t>(3 * p1));
  for (int span = degree; span < n; ++span) {
    const double a = knots[static_cast<std::size_t>(span)], b = knots[static_cast<std::size_t>(span + 1)];
    if (!(b > a)) continue;
    for (std::size_t q = 0; q < nodes.size(); ++q) {
      const double u = a + (b - a) * nodes[q], w = (b - a) * weights[q];
      basis_derivatives(knots, degree, span, u, 2, ders);
      for (int d = 0; d < 3; ++d)
        for (int r = 0; r < p1; ++r)
          for (int s = 0; s < p1; ++s)
            gram[static_cast<std::size_t>(d)][static_cast<std::size_t>((span - degree + r) * n + (span - degree + s))] +=
                w * (ders[static_cast<std::size_t>(d * p1 + r)] * ders[static_cast<std::size_t>(d * p1 + s)]);
    }
  }
  return gram;
}

namespace detail {

std::vector<double> thin_plate_band(int degree, int n_u, int n_v) {
  const auto gu = basis_gram_matrices(degree, n_u);
  const auto gv = n_v == n_u ? gu : basis_gram_matrices(degree, n_v);
  std::vector<double> band(static_cast<std::size_t>(n_u * n_v * half_band_size(degree)), 0.0);
  for_each_half_band_pair(n_u, n_v, degree, [&](int a, int c, std::size_t e) {
    // a = (i, j), c = (k, l): Gu_ik and Gv_jl.
    const auto ik = static_cast<std::size_t>((a / n_v) * n_u + c / n_v), jl = static_cast<std::size_t>((a % n_v) * n_v + c % n_v);
    band[e] = gu[2][ik] * gv[0][jl] + 2 * gu[1][ik] * gv[1][jl] + gu[0][ik] * gv[2][jl];
  });
  return band;
}

}  // namespace detail
}  // namespace meshfit
