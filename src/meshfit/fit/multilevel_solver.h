#pragma once

//! Iterative solver for the graph-Laplacian systems of mesh parametrization (M-matrices with a
//! mesh's sparsity, not necessarily symmetric): BiCGSTAB preconditioned by a smoothed-aggregation
//! multigrid W-cycle (greedy vertex aggregates; prolongation P = (I - 2/3 D^-1 A) P0 with P0 the
//! aggregates' indicator, restriction P^T, Galerkin coarse operators; one forward Gauss-Seidel
//! sweep before and one backward after the coarse correction, which visits the next level twice
//! unless that is the coarsest; a sparse LU at the coarsest level).
//! Multigrid keeps the work per unknown about constant, where the fill of a sparse factorization of
//! a 2D mesh grows faster: on a 141 x 141 grid patch it takes 6 iterations to a residual of 1e-8
//! (8 with a V-cycle).
//! The two columns are one solve on the calling thread: every vector holds both side by side, so
//! that each pass over a matrix serves both with two-wide arithmetic, and the Gauss-Seidel sweeps
//! take the rows of the level's two halves in alternation (two independent dependency chains; an
//! ordering of the sweep, not an approximation of it).
//! Deterministic whatever the thread count: the set-up builds rows in fixed slots and chunks joined
//! in order, and the solve runs on one thread. The set-up writes P and the coarse operators
//! straight into compressed storage (no triplet lists or general sparse products).

#include <Eigen/Sparse>
#include <memory>
#include <vector>

namespace meshfit {

struct MultilevelOptions {
  int max_iterations = 200;      //!< BiCGSTAB iterations
  //! Stop coarsening at or below this many unknowns: a 141 x 141 grid patch gets levels of 19,600,
  //! 2,209, 182 and 21 unknowns, where a sparse LU of the 21 costs less than one of the 182 and the
  //! iterations stay the same.
  int coarsest_size = 100;
};

class MultilevelSolver {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  using Block = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

  //! Builds the hierarchy. \pre a is square with a non-zero diagonal (rows with zero diagonal make
  //! the solve fail, reported by `solve`'s return value).
  explicit MultilevelSolver(const Matrix& a, const MultilevelOptions& options = {});
  //! The same, taking a's storage (a is left empty).
  explicit MultilevelSolver(Matrix&& a, const MultilevelOptions& options = {});
  ~MultilevelSolver();
  MultilevelSolver(MultilevelSolver&&) noexcept;
  MultilevelSolver& operator=(MultilevelSolver&&) noexcept;

  //! Where an iteration starts.
  enum class Start {
    given,   //!< from x as passed
    //! From the nested-iteration (full multigrid) guess, x as passed unread: b restricted to each
    //! level, the coarsest solved exactly, each finer level started from the prolonged solution of
    //! the one below and corrected by one cycle. On a 141 x 141 grid patch a solve to 1e-5 takes 3
    //! BiCGSTAB iterations from it, against 4 from a zero start. Its error is smooth, and larger
    //! than a zero start's at the same residual (parametrize.cpp).
    nested,
  };

  //! Solves A x = b for both columns from `start` until |b - A x| <= tolerance |b| in each column.
  //! Returns true when both met it (x finite). False leaves each column of x at its last iterate
  //! when that is finite; otherwise, from a given start, unchanged, and from the nested start (which
  //! iterates in x) as the iteration left it.
  bool solve(const Eigen::MatrixX2d& b, Eigen::MatrixX2d& x, double tolerance, Start start = Start::given) const;
  //! The same with the columns side by side (the solve's own layout: no copies; x is sized and
  //! cleared when its rows are not b's).
  bool solve(const Block& b, Block& x, double tolerance, Start start = Start::given) const;

  int levels() const;
  const Matrix& matrix() const;  //!< A, as given
  int last_iterations() const { return iterations_; }  //!< BiCGSTAB iterations of the last solve

 private:
  struct Hierarchy;
  std::unique_ptr<Hierarchy> h_;
  MultilevelOptions options_;
  mutable int iterations_ = 0;
};

}  // namespace meshfit
