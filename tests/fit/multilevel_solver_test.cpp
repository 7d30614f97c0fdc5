#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

#include <Eigen/SparseLU>

#include "grid_laplacian.h"
#include "meshfit/fit/multilevel_solver.h"

namespace meshfit {
namespace {

using Matrix = MultilevelSolver::Matrix;
using test::grid_laplacian;

Eigen::MatrixX2d direct_solve(const Matrix& a, const Eigen::MatrixX2d& b) {
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(Eigen::SparseMatrix<double>{a});
  return lu.solve(b);
}

TEST(MultilevelSolver, solves_a_large_non_symmetric_mesh_laplacian_to_the_tolerance) {
  // Given a 120 x 120 grid Laplacian with 30% asymmetric weights and two random right-hand sides
  const Matrix a = grid_laplacian(120, 1, 0.3);
  Eigen::MatrixX2d b = Eigen::MatrixX2d::Random(a.rows(), 2);
  const MultilevelSolver solver(a);
  // When it is solved to 1e-10 from zero
  Eigen::MatrixX2d x = Eigen::MatrixX2d::Zero(a.rows(), 2);
  ASSERT_TRUE(solver.solve(b, x, 1e-10));
  // Then the hierarchy has several levels, the residual meets the tolerance, the solution is the
  // direct one, and the multigrid kept the iteration count small (plain BiCGSTAB needs hundreds)
  EXPECT_GE(solver.levels(), 3);
  for (int c = 0; c < 2; ++c) EXPECT_LE((b.col(c) - a * x.col(c)).norm(), 1e-10 * b.col(c).norm());
  EXPECT_LT((x - direct_solve(a, b)).norm(), 1e-7 * x.norm());
  EXPECT_LE(solver.last_iterations(), 30);
}

TEST(MultilevelSolver, solves_any_order_of_the_unknowns) {
  // Given a 90 x 90 grid Laplacian with its unknowns reordered so that grid neighbours sit half the
  // matrix apart (even grid positions first, then odd: the rows that the sweeps take as one step
  // are neighbours almost everywhere) and also in a random order
  const Matrix grid = grid_laplacian(90, 7, 0.3);
  const auto n = static_cast<int>(grid.rows());
  std::vector<int> interleaved(static_cast<std::size_t>(n)), shuffled(static_cast<std::size_t>(n));
  for (int g = 0; g < n; ++g) interleaved[static_cast<std::size_t>(g)] = g % 2 == 0 ? g / 2 : (n + 1) / 2 + g / 2;
  std::iota(shuffled.begin(), shuffled.end(), 0);
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(8));
  for (const std::vector<int>& order : {interleaved, shuffled}) {
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm(n);
    for (int g = 0; g < n; ++g) perm.indices()[g] = order[static_cast<std::size_t>(g)];
    const Eigen::SparseMatrix<double> permuted = perm * Eigen::SparseMatrix<double>(grid) * perm.transpose();
    const Matrix a(permuted);
    const Eigen::MatrixX2d b = Eigen::MatrixX2d::Random(n, 2);
    const MultilevelSolver solver(a);
    // When it is solved to 1e-10 from zero and from the nested start
    for (const auto start : {MultilevelSolver::Start::given, MultilevelSolver::Start::nested}) {
      Eigen::MatrixX2d x = Eigen::MatrixX2d::Zero(n, 2);
      ASSERT_TRUE(solver.solve(b, x, 1e-10, start));
      // Then the solution is the direct one, in a few iterations
      EXPECT_LT((x - direct_solve(a, b)).norm(), 1e-7 * x.norm());
      EXPECT_LE(solver.last_iterations(), 30);
    }
  }
}

TEST(MultilevelSolver, continues_from_a_loose_solution_to_a_tight_one) {
  const Matrix a = grid_laplacian(60, 2, 0.1);
  const Eigen::MatrixX2d b = Eigen::MatrixX2d::Random(a.rows(), 2);
  const MultilevelSolver solver(a);
  Eigen::MatrixX2d x = Eigen::MatrixX2d::Zero(a.rows(), 2);
  ASSERT_TRUE(solver.solve(b, x, 1e-4));
  const double loose = (b - a * x).norm();
  ASSERT_TRUE(solver.solve(b, x, 1e-12));
  EXPECT_LT((b - a * x).norm(), 1e-6 * loose);
}

TEST(MultilevelSolver, a_nested_start_meets_the_tolerance_in_fewer_iterations) {
  // Given a 140 x 140 grid Laplacian whose solutions are smooth functions of the grid position (the
  // parametrization's case: right-hand sides A x for x linear and quadratic in the position)
  const int k = 140;
  const Matrix a = grid_laplacian(k, 6, 0.3);
  const Eigen::MatrixX2d smooth = test::smooth_grid_solution(k);
  const Eigen::MatrixX2d b = a * smooth;
  const MultilevelSolver solver(a);
  ASSERT_GE(solver.levels(), 3);
  // When it is solved to 1e-5 from zero and from the nested start (whatever x holds before)
  Eigen::MatrixX2d from_zero = Eigen::MatrixX2d::Zero(a.rows(), 2);
  ASSERT_TRUE(solver.solve(b, from_zero, 1e-5));
  const int zero_iterations = solver.last_iterations();
  Eigen::MatrixX2d nested = Eigen::MatrixX2d::Constant(a.rows(), 2, std::numeric_limits<double>::quiet_NaN());
  ASSERT_TRUE(solver.solve(b, nested, 1e-5, MultilevelSolver::Start::nested));
  // Then both meet the tolerance, the nested start in fewer iterations
  for (int c = 0; c < 2; ++c) EXPECT_LE((b.col(c) - a * nested.col(c)).norm(), 1e-5 * b.col(c).norm());
  EXPECT_LT(solver.last_iterations(), zero_iterations) << "nested " << solver.last_iterations() << ", zero " << zero_iterations;
  // And it goes on from there to a tight tolerance like any start
  ASSERT_TRUE(solver.solve(b, nested, 1e-12));
  EXPECT_LT((nested - smooth).norm(), 1e-8 * smooth.norm());
}

TEST(MultilevelSolver, small_systems_are_solved_directly_from_either_start) {
  const Matrix a = grid_laplacian(10, 3, 0.2);
  const MultilevelSolver solver(a);
  EXPECT_EQ(solver.levels(), 1);
  const Eigen::MatrixX2d b = Eigen::MatrixX2d::Random(a.rows(), 2);
  for (const auto start : {MultilevelSolver::Start::given, MultilevelSolver::Start::nested}) {
    // The nested start does not read x: NaN there would stay in a solve that started from it.
    Eigen::MatrixX2d x = start == MultilevelSolver::Start::nested
                             ? Eigen::MatrixX2d::Constant(a.rows(), 2, std::numeric_limits<double>::quiet_NaN())
                             : Eigen::MatrixX2d::Zero(a.rows(), 2);
    ASSERT_TRUE(solver.solve(b, x, 1e-12, start));
    EXPECT_LT((x - direct_solve(a, b)).norm(), 1e-10 * x.norm());
  }
}

TEST(MultilevelSolver, a_zero_diagonal_is_reported_not_divided_by) {
  Matrix a = grid_laplacian(30, 4, 0.0);
  a.coeffRef(5, 5) = 0.0;
  const MultilevelSolver solver(a);
  const Eigen::MatrixX2d b = Eigen::MatrixX2d::Ones(a.rows(), 2);
  Eigen::MatrixX2d x = Eigen::MatrixX2d::Zero(a.rows(), 2);
  EXPECT_FALSE(solver.solve(b, x, 1e-10));
  EXPECT_TRUE(x.isZero());
}

TEST(MultilevelSolver, is_deterministic) {
  const Matrix a = grid_laplacian(80, 5, 0.3);
  const Eigen::MatrixX2d b = Eigen::MatrixX2d::Random(a.rows(), 2);
  Eigen::MatrixX2d x1 = Eigen::MatrixX2d::Zero(a.rows(), 2), x2 = x1;
  ASSERT_TRUE(MultilevelSolver(a).solve(b, x1, 1e-9));
  ASSERT_TRUE(MultilevelSolver(a).solve(b, x2, 1e-9));
  EXPECT_EQ(x1, x2);
}

}  // namespace
}  // namespace meshfit
