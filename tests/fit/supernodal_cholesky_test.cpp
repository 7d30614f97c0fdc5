#include "meshfit/fit/supernodal_cholesky.h"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/SparseCholesky>
#include <tbb/task_arena.h>

#include "block_spd.h"
#include "meshfit/core/error.h"

namespace meshfit {
namespace {

using Matrix = SupernodalCholesky::Matrix;

//! The lower triangle of test::block_spd (dense SPD blocks over a k by k grid's neighbours).
Matrix block_spd(int k, int block, unsigned seed, double shift) {
  const Eigen::MatrixXd lower = test::block_spd(k, block, seed, shift).triangularView<Eigen::Lower>();
  Matrix a = lower.sparseView();
  a.makeCompressed();
  return a;
}

TEST(SupernodalCholesky, solves_as_the_simplicial_factorization_within_round_off) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    // Given a sparse SPD matrix made of overlapping dense blocks
    const Matrix a = block_spd(20, 7, seed, 0.5);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    Eigen::MatrixXd b(a.rows(), 3);
    for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = value(rng);
    // When it is factorized by supernodes and by Eigen's SimplicialLLT
    SupernodalCholesky chol;
    chol.analyze_pattern(a);
    ASSERT_TRUE(chol.factorize(a));
    const Eigen::MatrixXd x = chol.solve(b);
    const Eigen::SimplicialLLT<Matrix, Eigen::Lower, Eigen::AMDOrdering<int>> reference(a);
    ASSERT_EQ(reference.info(), Eigen::Success);
    const Eigen::MatrixXd expected = reference.solve(b);
    // Then both solve it to round-off, with supernodes of more than one column
    EXPECT_LE((x - expected).norm(), 1e-12 * expected.norm()) << "seed " << seed;
    EXPECT_LE((a.selfadjointView<Eigen::Lower>() * x - b).norm(), 1e-12 * b.norm());
    EXPECT_LT(chol.supernodes(), static_cast<std::size_t>(a.rows()));
  }
}

TEST(SupernodalCholesky, groups_of_indistinguishable_columns_stay_together) {
  // Given a matrix whose unknowns come in groups of 3 with equal patterns (A kron a 3x3 SPD block)
  const Matrix small = block_spd(12, 5, 5, 0.5);
  const Eigen::Matrix3d k{{2.0, 0.5, 0.1}, {0.5, 3.0, 0.2}, {0.1, 0.2, 4.0}};
  std::vector<Eigen::Triplet<double, int>> t;
  for (int j = 0; j < small.outerSize(); ++j)
    for (Matrix::InnerIterator it(small, j); it; ++it)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          if (3 * it.row() + a >= 3 * j + b) t.emplace_back(3 * static_cast<int>(it.row()) + a, 3 * j + b, it.value() * k(a, b));
  Matrix a(3 * small.rows(), 3 * small.cols());
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  SupernodalCholesky chol;
  chol.analyze_pattern(a);
  ASSERT_TRUE(chol.factorize(a));
  // Then it solves as SimplicialLLT, each group within one supernode (at most a third as many)
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(a.rows(), 3);
  const Eigen::SimplicialLLT<Matrix, Eigen::Lower, Eigen::AMDOrdering<int>> reference(a);
  EXPECT_LE((chol.solve(b) - reference.solve(b)).norm(), 1e-12 * reference.solve(b).norm());
  EXPECT_LE(chol.supernodes(), static_cast<std::size_t>(small.rows()));
}

TEST(SupernodalCholesky, refactorizes_new_values_on_the_same_pattern) {
  Matrix a = block_spd(12, 5, 7, 0.5);
  SupernodalCholesky chol;
  chol.analyze_pattern(a);
  ASSERT_TRUE(chol.factorize(a));
  // New values, same pattern: the solve is that of the new matrix
  for (Eigen::Index k = 0; k < a.nonZeros(); ++k) a.valuePtr()[k] *= 1.0 + 0.01 * static_cast<double>(k % 7);
  for (Eigen::Index j = 0; j < a.cols(); ++j) a.coeffRef(j, j) += 1.0;
  ASSERT_TRUE(chol.factorize(a));
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(a.rows(), 2);
  const Eigen::MatrixXd x = chol.solve(b);
  EXPECT_LE((a.selfadjointView<Eigen::Lower>() * x - b).norm(), 1e-12 * b.norm());
  // The same values give bitwise the same factor and solution
  SupernodalCholesky again;
  again.analyze_pattern(a);
  ASSERT_TRUE(again.factorize(a));
  EXPECT_EQ(again.solve(b), x);
}

TEST(SupernodalCholesky, a_large_factor_is_the_same_on_one_thread_and_on_all) {
  // Large enough for the subtrees of the elimination tree to run in parallel.
  const Matrix a = block_spd(45, 7, 9, 0.5);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  Eigen::MatrixXd b(a.rows(), 3);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = value(rng);
  SupernodalCholesky all, one;
  all.analyze_pattern(a);
  one.analyze_pattern(a);
  ASSERT_GE(all.factor_nonzeros(), std::size_t{1} << 16);
  ASSERT_TRUE(all.factorize(a));
  bool ok = false;
  tbb::task_arena(1).execute([&] { ok = one.factorize(a); });
  ASSERT_TRUE(ok);
  const Eigen::MatrixXd x = all.solve(b);
  EXPECT_EQ(x, one.solve(b));  // bitwise
  const Eigen::SimplicialLLT<Matrix, Eigen::Lower, Eigen::AMDOrdering<int>> reference(a);
  ASSERT_EQ(reference.info(), Eigen::Success);
  EXPECT_LE((x - reference.solve(b)).norm(), 1e-11 * x.norm());
  // A failing pivot is reported on this path too, and the factor is not used.
  Matrix bad = a;
  bad.coeffRef(bad.rows() / 3, bad.rows() / 3) = -1.0;
  EXPECT_FALSE(all.factorize(bad));
  EXPECT_THROW(all.solve(b), Error);
}

TEST(SupernodalCholesky, reports_a_matrix_that_is_not_positive_definite) {
  Matrix a = block_spd(10, 5, 4, 0.5);
  SupernodalCholesky chol;
  chol.analyze_pattern(a);
  a.coeffRef(a.rows() / 2, a.rows() / 2) = -1.0;
  EXPECT_FALSE(chol.factorize(a));
  EXPECT_THROW(chol.solve(Eigen::MatrixXd::Ones(a.rows(), 1)), Error);
  Matrix other = block_spd(11, 5, 4, 0.5);
  EXPECT_THROW(chol.factorize(other), Error);
}

TEST(SupernodalCholesky, empty_and_diagonal_matrices) {
  SupernodalCholesky chol;
  Matrix empty(0, 0);
  empty.makeCompressed();
  chol.analyze_pattern(empty);
  ASSERT_TRUE(chol.factorize(empty));
  EXPECT_EQ(chol.solve(Eigen::MatrixXd(0, 3)).rows(), 0);
  Matrix d(3, 3);
  d.insert(0, 0) = 4;
  d.insert(1, 1) = 9;
  d.insert(2, 2) = 16;
  d.makeCompressed();
  chol.analyze_pattern(d);
  ASSERT_TRUE(chol.factorize(d));
  EXPECT_TRUE(chol.solve(Eigen::Vector3d(4, 9, 16)).isApprox(Eigen::Vector3d(1, 1, 1), 1e-15));
}

}  // namespace
}  // namespace meshfit
