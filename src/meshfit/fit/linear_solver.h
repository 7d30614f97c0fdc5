#pragma once
//! \file
//! The fit's sparse direct solvers behind one seam: SuiteSparse (CHOLMOD's supernodal Cholesky,
//! UMFPACK's LU) where meshfit was built with it, Eigen's own sparse solvers (SimplicialLLT,
//! SparseLU) otherwise or when asked for. Each backend is deterministic: the same matrix gives
//! bitwise the same solution whatever the thread count, as long as the BLAS SuiteSparse links to is
//! (Debian's default libblas3, the reference BLAS, is single-threaded; with a threaded OpenBLAS set
//! OPENBLAS_NUM_THREADS=1 for results independent of the machine's cores).
//! A solver object is used by one thread at a time; distinct objects may run concurrently.

#include <memory>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace meshfit {

enum class SparseBackend {
  eigen,        //!< Eigen's SimplicialLLT (AMD ordering) and SparseLU (COLAMD ordering)
  suitesparse,  //!< CHOLMOD's supernodal LL^T and UMFPACK's LU
  own,          //!< for the measurement only: SupernodalCholesky; the parametrization's multigrid
};

//! suitesparse when meshfit was built with it, else eigen.
SparseBackend default_sparse_backend();
//! Whether this build has `backend` (eigen always).
bool has_sparse_backend(SparseBackend backend);
//! "eigen" / "suitesparse".
const char* sparse_backend_name(SparseBackend backend);

//! A = L L^T (with a fill-reducing permutation) of a sparse symmetric positive definite matrix
//! given by its lower triangle (entries above the diagonal are ignored). The symbolic analysis is
//! kept: matrices of one pattern are factorized again numerically only (`analyze` once, then
//! `factorize` per change of the values).
class SparseCholesky {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  //! \throw SolverError when this build lacks `backend`.
  explicit SparseCholesky(SparseBackend backend = default_sparse_backend());
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  //! Ordering and symbolic factorization of `lower`'s pattern. \pre lower is square and compressed.
  void analyze(const Matrix& lower);
  //! Numeric factorization of `lower`, which has the pattern given to `analyze` (only the values
  //! may differ). \throw SolverError when it is not (numerically) positive definite; the solver is
  //! then not factorized, the analysis stays.
  void factorize(const Matrix& lower);
  //! A^-1 b, one column per right-hand side. \pre factorized. \throw SolverError when the
  //! solution is not finite.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;

  bool analyzed() const;
  bool factorized() const;
  SparseBackend backend() const { return backend_; }

 private:
  struct Impl;
  SparseBackend backend_;
  std::unique_ptr<Impl> impl_;
};

//! P A Q = L U of a sparse square matrix, not necessarily symmetric.
class SparseLu {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  //! \throw SolverError when this build lacks `backend`.
  explicit SparseLu(SparseBackend backend = default_sparse_backend());
  ~SparseLu();
  SparseLu(SparseLu&&) noexcept;
  SparseLu& operator=(SparseLu&&) noexcept;

  //! Analysis and factorization of `a`. \pre a is square and compressed. \throw SolverError when
  //! `a` is (numerically) singular.
  void compute(const Matrix& a);
  //! A^-1 b after a successful compute. \throw SolverError when the solution is not finite.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;

  SparseBackend backend() const { return backend_; }

 private:
  struct Impl;
  SparseBackend backend_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace meshfit
