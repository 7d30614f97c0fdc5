#pragma once
//! \file
//! The fit's sparse direct solvers behind one seam, each with a choice of backend: the SPD
//! least-squares systems (PatchFitter) by SparseCholesky, the parametrization's non-symmetric
//! systems where its multigrid iteration does not converge (parametrize.cpp) by SparseLu.
//! Backends: meshfit's SupernodalCholesky (supernodal_cholesky.h), Eigen's sparse solvers, and
//! SuiteSparse's CHOLMOD and UMFPACK where meshfit was built with them (found at configure time).
//! The defaults are the fastest on the fit's systems: SupernodalCholesky and, where built, UMFPACK
//! (docs/performance.md, "Linear solvers").
//! Each backend is deterministic: the same matrix gives bitwise the same solution whatever the
//! thread count, as long as the BLAS that SuiteSparse calls is (Debian's default libblas3, the
//! reference BLAS, is single-threaded; with a threaded OpenBLAS set OPENBLAS_NUM_THREADS=1). CHOLMOD
//! runs parts of its factorization in an OpenMP team of its own beside TBB's workers; that changes
//! its speed, not its results.
//! A solver object is used by one thread at a time; distinct objects may run concurrently.

#include <atomic>
#include <memory>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace meshfit {

enum class CholeskyBackend {
  supernodal,  //!< SupernodalCholesky (AMD on the quotient graph, dense supernodes)
  eigen,       //!< Eigen's SimplicialLLT (AMD ordering)
  cholmod,     //!< SuiteSparse's CHOLMOD, supernodal LL^T (Eigen's CholmodSupernodalLLT)
};

enum class LuBackend {
  eigen,    //!< Eigen's SparseLU (COLAMD ordering)
  umfpack,  //!< SuiteSparse's UMFPACK (Eigen's UmfPackLU)
};

//! supernodal.
CholeskyBackend default_cholesky_backend();
//! umfpack where meshfit was built with SuiteSparse, else eigen.
LuBackend default_lu_backend();
//! Whether this build has the backend (all but cholmod and umfpack always).
bool has_backend(CholeskyBackend backend);
bool has_backend(LuBackend backend);
//! "supernodal", "eigen", "cholmod", "umfpack".
const char* backend_name(CholeskyBackend backend);
const char* backend_name(LuBackend backend);

//! A = L L^T (with a fill-reducing permutation) of a sparse symmetric positive definite matrix
//! given by its lower triangle (entries above the diagonal are ignored). The symbolic analysis is
//! kept: matrices of one pattern are factorized again numerically only (`analyze` once, then
//! `factorize` per change of the values).
class SparseCholesky {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  //! \throw SolverError when this build lacks `backend`.
  explicit SparseCholesky(CholeskyBackend backend = default_cholesky_backend());
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  //! Ordering and symbolic factorization of `lower`'s pattern.
  //! \pre lower is square and compressed, with every diagonal entry stored.
  void analyze(const Matrix& lower);
  //! Numeric factorization of `lower`, which has the pattern given to `analyze` (only the values
  //! may differ); analyzes first when not analyzed. \throw SolverError when it is not (numerically)
  //! positive definite; the solver is then not factorized, the analysis stays.
  void factorize(const Matrix& lower);
  //! A^-1 b, one column per right-hand side. \throw SolverError when not factorized or the
  //! solution is not finite.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;

  bool analyzed() const;
  bool factorized() const;
  CholeskyBackend backend() const { return backend_; }
  //! A flag the supernodal backend's factorization polls between supernodes (core/cancel.h):
  //! once it is set, `factorize` stops and throws SolverError (the caller tells the two apart by
  //! the flag). The other backends do not poll it.
  void set_cancel(const std::atomic<bool>* flag);

 private:
  struct Impl;
  CholeskyBackend backend_;
  std::unique_ptr<Impl> impl_;
};

//! P A Q = L U of a sparse square matrix, not necessarily symmetric.
class SparseLu {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  //! \throw SolverError when this build lacks `backend`.
  explicit SparseLu(LuBackend backend = default_lu_backend());
  ~SparseLu();
  SparseLu(SparseLu&&) noexcept;
  SparseLu& operator=(SparseLu&&) noexcept;

  //! Analysis and factorization of `a` (copied: the solver keeps what it needs).
  //! \pre a is square. \throw SolverError when `a` is (numerically) singular.
  void compute(const Matrix& a);
  //! A^-1 b, one column per right-hand side. \throw SolverError when not factorized or the
  //! solution is not finite.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;

  LuBackend backend() const { return backend_; }

 private:
  struct Impl;
  LuBackend backend_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace meshfit
