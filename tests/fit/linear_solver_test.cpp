#include "meshfit/fit/linear_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <string>
#include <random>
#include <vector>

#include "block_spd.h"
#include "meshfit/core/error.h"

namespace meshfit {
namespace {

using Matrix = SparseCholesky::Matrix;
using test::block_spd;

Matrix sparse(const Eigen::MatrixXd& dense) {
  Matrix a = dense.sparseView();
  a.makeCompressed();
  return a;
}

Matrix lower(const Eigen::MatrixXd& dense) { return sparse(dense.triangularView<Eigen::Lower>()); }

//! Lower triangle of the pattern of `a` with the values of `dense` at those places.
Matrix with_values(const Matrix& pattern, const Eigen::MatrixXd& dense) {
  Matrix a = pattern;
  for (Eigen::Index c = 0; c < a.outerSize(); ++c)
    for (Matrix::InnerIterator it(a, c); it; ++it) it.valueRef() = dense(it.row(), it.col());
  return a;
}

Eigen::MatrixXd random_columns(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  Eigen::MatrixXd b(rows, cols);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = value(rng);
  return b;
}

//! A k by k grid M-matrix with diagonals (a triangulated grid's graph), as the mean-value map's:
//! positive non-symmetric weights, each row's diagonal the sum of its weights plus one to a fixed
//! boundary where the row is on the grid's border.
Eigen::MatrixXd grid_m_matrix(int k, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> weight(0.2, 1.0);
  const int n = k * k;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int y = 0; y < k; ++y)
    for (int x = 0; x < k; ++x)
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}, std::pair{-1, 0}, std::pair{0, -1}, std::pair{-1, -1}}) {
        const int x2 = x + dx, y2 = y + dy, i = y * k + x;
        const double w = weight(rng);
        a(i, i) += w;
        if (x2 >= 0 && x2 < k && y2 >= 0 && y2 < k) a(i, y2 * k + x2) -= w;
      }
  return a;
}

template <class Backend>
std::vector<Backend> available(std::initializer_list<Backend> all) {
  std::vector<Backend> result;
  for (const Backend b : all)
    if (has_backend(b)) result.push_back(b);
  return result;
}

class Cholesky : public ::testing::TestWithParam<CholeskyBackend> {};
class Lu : public ::testing::TestWithParam<LuBackend> {};

TEST_P(Cholesky, solves_a_known_spd_system) {
  // Given a sparse SPD matrix and a known solution
  const Eigen::MatrixXd dense = block_spd(20, 7, 1, 0.5);
  const Eigen::MatrixXd expected = random_columns(dense.rows(), 3, 2);
  // When its lower triangle is factorized and A x = A expected solved
  SparseCholesky chol(GetParam());
  chol.analyze(lower(dense));
  chol.factorize(lower(dense));
  const Eigen::MatrixXd x = chol.solve(dense * expected);
  // Then x is the known solution within round-off
  EXPECT_EQ(chol.backend(), GetParam());
  EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-10);
}

TEST_P(Cholesky, reads_only_the_lower_triangle) {
  const Eigen::MatrixXd dense = block_spd(12, 5, 3, 0.5);
  Eigen::MatrixXd garbage_above = dense;
  garbage_above.triangularView<Eigen::StrictlyUpper>().setConstant(1e6);
  const Eigen::MatrixXd b = random_columns(dense.rows(), 2, 4);
  SparseCholesky from_lower(GetParam()), from_full(GetParam());
  from_lower.factorize(lower(dense));
  from_full.factorize(sparse(garbage_above));
  EXPECT_LT((from_lower.solve(b) - from_full.solve(b)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_P(Cholesky, keeps_its_analysis_across_new_values) {
  // Given one pattern with two sets of values
  const Eigen::MatrixXd first = block_spd(16, 6, 5, 0.5);
  const Matrix pattern = lower(first);
  Eigen::MatrixXd second = 2.0 * first;
  second.diagonal().array() += 3.0;
  const Eigen::MatrixXd b = random_columns(first.rows(), 3, 6);
  // When analyzed once and factorized for each
  SparseCholesky chol(GetParam());
  chol.analyze(pattern);
  chol.factorize(pattern);
  const Eigen::MatrixXd x1 = chol.solve(b);
  chol.factorize(with_values(pattern, second));
  const Eigen::MatrixXd x2 = chol.solve(b);
  // Then each solves its own matrix, and refactorizing the first gives bitwise its first solution
  EXPECT_TRUE(chol.analyzed());
  EXPECT_LT((first * x1 - b).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((second * x2 - b).cwiseAbs().maxCoeff(), 1e-10);
  chol.factorize(pattern);
  EXPECT_EQ(chol.solve(b), x1);
}

TEST_P(Cholesky, an_indefinite_matrix_throws_solver_error) {
  // Given an SPD matrix and the same pattern made indefinite (one negative diagonal entry)
  const Eigen::MatrixXd spd = block_spd(10, 5, 7, 0.5);
  Eigen::MatrixXd indefinite = spd;
  indefinite(17, 17) = -10.0;
  SparseCholesky chol(GetParam());
  chol.analyze(lower(spd));
  // Then factorizing it throws and leaves the solver unfactorized; the SPD values still factorize
  EXPECT_THROW(chol.factorize(lower(indefinite)), SolverError);
  EXPECT_FALSE(chol.factorized());
  EXPECT_THROW(chol.solve(Eigen::MatrixXd::Ones(spd.rows(), 1)), SolverError);
  chol.factorize(lower(spd));
  const Eigen::MatrixXd b = random_columns(spd.rows(), 1, 8);
  EXPECT_LT((spd * chol.solve(b) - b).cwiseAbs().maxCoeff(), 1e-10);
}

TEST_P(Cholesky, a_singular_matrix_throws_solver_error) {
  // An SPD matrix with one row and column cleared but the diagonal entry kept (stored as 0):
  // positive semidefinite, a zero pivot.
  Eigen::MatrixXd singular = block_spd(10, 5, 9, 0.5);
  singular.row(5).setZero();
  singular.col(5).setZero();
  Matrix a = lower(singular);
  a.coeffRef(5, 5) = 0.0;
  a.makeCompressed();
  SparseCholesky chol(GetParam());
  EXPECT_THROW(chol.factorize(a), SolverError);
}

TEST_P(Cholesky, the_same_matrix_gives_bitwise_the_same_solution) {
  const Eigen::MatrixXd spd = block_spd(20, 7, 13, 0.5);
  const Eigen::MatrixXd b = random_columns(spd.rows(), 3, 14);
  SparseCholesky c1(GetParam()), c2(GetParam());
  c1.factorize(lower(spd));
  c2.factorize(lower(spd));
  EXPECT_EQ(c1.solve(b), c2.solve(b));
}

INSTANTIATE_TEST_SUITE_P(Backends, Cholesky,
                         ::testing::ValuesIn(available({CholeskyBackend::supernodal, CholeskyBackend::eigen, CholeskyBackend::cholmod})),
                         [](const ::testing::TestParamInfo<CholeskyBackend>& p) { return std::string(backend_name(p.param)); });

TEST_P(Lu, solves_a_known_non_symmetric_system) {
  const Eigen::MatrixXd a = grid_m_matrix(25, 10);
  ASSERT_GT((a - a.transpose()).cwiseAbs().maxCoeff(), 0.1);
  const Eigen::MatrixXd expected = random_columns(a.rows(), 2, 11);
  SparseLu lu(GetParam());
  lu.compute(sparse(a));  // a temporary: the solver keeps its own copy
  EXPECT_EQ(lu.backend(), GetParam());
  EXPECT_LT((lu.solve(a * expected) - expected).cwiseAbs().maxCoeff(), 1e-10);
}

TEST_P(Lu, a_singular_matrix_throws_solver_error) {
  Eigen::MatrixXd a = grid_m_matrix(8, 12);
  a.row(20).setZero();
  a.col(20).setZero();
  SparseLu lu(GetParam());
  EXPECT_THROW(lu.compute(sparse(a)), SolverError);
  EXPECT_THROW(lu.solve(Eigen::MatrixXd::Ones(a.rows(), 1)), SolverError);
}

TEST_P(Lu, the_same_matrix_gives_bitwise_the_same_solution) {
  const Eigen::MatrixXd a = grid_m_matrix(20, 15);
  const Eigen::MatrixXd b = random_columns(a.rows(), 2, 16);
  SparseLu l1(GetParam()), l2(GetParam());
  l1.compute(sparse(a));
  l2.compute(sparse(a));
  EXPECT_EQ(l1.solve(b), l2.solve(b));
}

INSTANTIATE_TEST_SUITE_P(Backends, Lu, ::testing::ValuesIn(available({LuBackend::eigen, LuBackend::umfpack})),
                         [](const ::testing::TestParamInfo<LuBackend>& p) { return std::string(backend_name(p.param)); });

TEST(LinearSolverBackends, the_cholesky_backends_agree_within_round_off) {
  const Eigen::MatrixXd spd = block_spd(20, 7, 16, 0.5);
  const Eigen::MatrixXd b = random_columns(spd.rows(), 3, 17);
  SparseCholesky reference(CholeskyBackend::eigen);
  reference.factorize(lower(spd));
  for (const CholeskyBackend backend : available({CholeskyBackend::supernodal, CholeskyBackend::cholmod})) {
    SparseCholesky other(backend);
    other.factorize(lower(spd));
    EXPECT_LT((reference.solve(b) - other.solve(b)).cwiseAbs().maxCoeff(), 1e-11) << backend_name(backend);
  }
}

TEST(LinearSolverBackends, the_defaults_are_the_fastest_built) {
  EXPECT_EQ(default_cholesky_backend(), CholeskyBackend::supernodal);
  EXPECT_EQ(default_lu_backend(), has_backend(LuBackend::umfpack) ? LuBackend::umfpack : LuBackend::eigen);
  EXPECT_EQ(has_backend(CholeskyBackend::cholmod), has_backend(LuBackend::umfpack));  // both SuiteSparse
}

TEST(LinearSolverBackends, the_suitesparse_backends_are_made_exactly_when_the_build_has_them) {
  // A build without SuiteSparse (CMake did not find it) refuses them with a SolverError.
  if (has_backend(CholeskyBackend::cholmod)) {
    EXPECT_EQ(SparseCholesky{CholeskyBackend::cholmod}.backend(), CholeskyBackend::cholmod);
    EXPECT_EQ(SparseLu{LuBackend::umfpack}.backend(), LuBackend::umfpack);
  } else {
    EXPECT_THROW(SparseCholesky{CholeskyBackend::cholmod}, SolverError);
    EXPECT_THROW(SparseLu{LuBackend::umfpack}, SolverError);
  }
}

}  // namespace
}  // namespace meshfit
