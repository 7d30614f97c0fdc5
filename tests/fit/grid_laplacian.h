#pragma once
//! \file
//! A test matrix for the multilevel solver, shared by its tests and benchmarks.

#include <random>
#include <utility>
#include <vector>

#include "meshfit/fit/multilevel_solver.h"

namespace meshfit::test {

//! A mesh-like M-matrix on a k x k grid with diagonals (a triangulated grid's graph): random
//! positive, non-symmetric edge weights, each row's diagonal the sum of its weights, plus the
//! weights to a fixed boundary ring (which makes it non-singular).
inline MultilevelSolver::Matrix grid_laplacian(int k, unsigned seed, double asymmetry) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> weight(0.2, 1.0), skew(1.0 - asymmetry, 1.0 + asymmetry);
  std::vector<Eigen::Triplet<double>> t;
  auto id = [k](int x, int y) { return y * k + x; };
  std::vector<double> diagonal(static_cast<std::size_t>(k * k), 0.0);
  for (int y = -1; y <= k; ++y)
    for (int x = -1; x <= k; ++x)
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}}) {
        const int x2 = x + dx, y2 = y + dy;
        const bool in1 = x >= 0 && x < k && y >= 0 && y < k, in2 = x2 >= 0 && x2 < k && y2 >= 0 && y2 < k;
        if (!in1 && !in2) continue;
        const double w = weight(rng);
        if (in1) {
          const double w1 = w * skew(rng);
          diagonal[static_cast<std::size_t>(id(x, y))] += w1;
          if (in2) t.emplace_back(id(x, y), id(x2, y2), -w1);
        }
        if (in2) {
          const double w2 = w * skew(rng);
          diagonal[static_cast<std::size_t>(id(x2, y2))] += w2;
          if (in1) t.emplace_back(id(x2, y2), id(x, y), -w2);
        }
      }
  for (int i = 0; i < k * k; ++i) t.emplace_back(i, i, diagonal[static_cast<std::size_t>(i)]);
  MultilevelSolver::Matrix a(k * k, k * k);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

//! Two solutions on grid_laplacian's k x k grid that are smooth functions of the grid position
//! (linear and quadratic in it: the parametrization's case), for right-hand sides A x.
inline Eigen::MatrixX2d smooth_grid_solution(int k) {
  Eigen::MatrixX2d smooth(k * k, 2);
  for (int y = 0; y < k; ++y)
    for (int x = 0; x < k; ++x) {
      const double s = (x + 1.0) / (k + 1), t = (y + 1.0) / (k + 1);
      smooth.row(y * k + x) << s + 0.3 * t, t * t - 0.5 * s * t;
    }
  return smooth;
}

}  // namespace meshfit::test
