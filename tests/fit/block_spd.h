#pragma once
//! \file
//! A test matrix for the sparse Cholesky factorizations, shared by their tests.

#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/Dense>

namespace meshfit::test {

//! A sparse SPD matrix made like the fit's boundary systems: dense SPD blocks over overlapping
//! index sets of a k by k grid's neighbours, plus `shift` on the diagonal (full, both triangles).
inline Eigen::MatrixXd block_spd(int k, int block, unsigned seed, double shift) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::uniform_int_distribution<int> cell(0, k * k - 1);
  const int n = k * k;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int b = 0; b < n / 2; ++b) {
    const int c = cell(rng);
    std::vector<int> ids;
    for (int d = 0; d < block; ++d) ids.push_back((c + d * (d % 2 ? 1 : k)) % n);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    Eigen::MatrixXd g(static_cast<Eigen::Index>(ids.size()), 3);
    for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = value(rng);
    const Eigen::MatrixXd local = g * g.transpose();
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (std::size_t j = 0; j < ids.size(); ++j) dense(ids[i], ids[j]) += local(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  }
  dense.diagonal().array() += shift;
  return dense;
}

}  // namespace meshfit::test
