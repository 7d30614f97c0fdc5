#include "meshfit/fit/linear_solver.h"

#include <optional>
#include <string>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#if defined(MESHFIT_HAVE_SUITESPARSE)
#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#endif

#include "meshfit/core/error.h"
#include "meshfit/fit/supernodal_cholesky.h"
#include <cstdlib>
#include <cstring>

namespace meshfit {
namespace {

SparseBackend available(SparseBackend backend) {
  if (!has_sparse_backend(backend))
    throw SolverError(std::string("sparse solver: this build has no ") + sparse_backend_name(backend) + " backend");
  return backend;
}

Eigen::MatrixXd finite_or_throw(Eigen::MatrixXd x, const char* what) {
  if (!x.allFinite()) throw SolverError(std::string(what) + ": the solution is not finite");
  return x;
}

}  // namespace

SparseBackend default_sparse_backend() {
  if (const char* e = std::getenv("MESHFIT_SPARSE_BACKEND")) {
    if (std::strcmp(e, "own") == 0) return SparseBackend::own;
    if (std::strcmp(e, "eigen") == 0) return SparseBackend::eigen;
  }
#if defined(MESHFIT_HAVE_SUITESPARSE)
  return SparseBackend::suitesparse;
#else
  return SparseBackend::eigen;
#endif
}

bool has_sparse_backend(SparseBackend backend) {
#if defined(MESHFIT_HAVE_SUITESPARSE)
  return backend == SparseBackend::eigen || backend == SparseBackend::suitesparse || backend == SparseBackend::own;
#else
  return backend == SparseBackend::eigen || backend == SparseBackend::own;
#endif
}

const char* sparse_backend_name(SparseBackend backend) {
  return backend == SparseBackend::suitesparse ? "suitesparse" : backend == SparseBackend::own ? "own" : "eigen";
}

// One of the backends' factorizations, made on first use.
struct SparseCholesky::Impl {
  using Eigen_ = Eigen::SimplicialLLT<Matrix, Eigen::Lower>;
  std::optional<Eigen_> eigen;
#if defined(MESHFIT_HAVE_SUITESPARSE)
  std::optional<Eigen::CholmodSupernodalLLT<Matrix, Eigen::Lower>> cholmod;
#endif
  std::optional<SupernodalCholesky> own;
  bool analyzed = false;
  bool factorized = false;
};

SparseCholesky::SparseCholesky(SparseBackend backend) : backend_(available(backend)), impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

bool SparseCholesky::analyzed() const { return impl_->analyzed; }
bool SparseCholesky::factorized() const { return impl_->factorized; }

void SparseCholesky::analyze(const Matrix& lower) {
  Impl& s = *impl_;
  s.analyzed = s.factorized = false;
#if defined(MESHFIT_HAVE_SUITESPARSE)
  if (backend_ == SparseBackend::suitesparse) {
    s.cholmod.emplace();
    s.cholmod->cholmod().print = 0;  // failures are reported by SolverError, not on stdout
    s.cholmod->analyzePattern(lower);
    if (s.cholmod->info() != Eigen::Success) throw SolverError("sparse Cholesky: the symbolic analysis failed");
    s.analyzed = true;
    return;
  }
#endif
  if (backend_ == SparseBackend::own) {
    s.own.emplace();
    s.own->analyze_pattern(lower);
    s.analyzed = true;
    return;
  }
  s.eigen.emplace();
  s.eigen->analyzePattern(lower);
  s.analyzed = true;
}

void SparseCholesky::factorize(const Matrix& lower) {
  Impl& s = *impl_;
  if (!s.analyzed) analyze(lower);
  s.factorized = false;
  Eigen::ComputationInfo info = Eigen::Success;
#if defined(MESHFIT_HAVE_SUITESPARSE)
  if (backend_ == SparseBackend::suitesparse) {
    s.cholmod->factorize(lower);
    info = s.cholmod->info();
  }
#endif
  if (backend_ == SparseBackend::eigen) {
    s.eigen->factorize(lower);
    info = s.eigen->info();
  }
  if (backend_ == SparseBackend::own && !s.own->factorize(lower)) info = Eigen::NumericalIssue;
  if (info != Eigen::Success) throw SolverError("sparse Cholesky: the matrix is not positive definite");
  s.factorized = true;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& b) const {
  const Impl& s = *impl_;
  if (!s.factorized) throw SolverError("sparse Cholesky: solve without a factorization");
#if defined(MESHFIT_HAVE_SUITESPARSE)
  if (backend_ == SparseBackend::suitesparse) return finite_or_throw(s.cholmod->solve(b), "sparse Cholesky");
#endif
  if (backend_ == SparseBackend::own) return finite_or_throw(s.own->solve(b), "sparse Cholesky");
  return finite_or_throw(s.eigen->solve(b), "sparse Cholesky");
}

struct SparseLu::Impl {
  std::optional<Eigen::SparseLU<Matrix, Eigen::COLAMDOrdering<int>>> eigen;
#if defined(MESHFIT_HAVE_SUITESPARSE)
  std::optional<Eigen::UmfPackLU<Matrix>> umfpack;
  Matrix a;  //!< the factorized matrix: UmfPackLU refers to it in its solves (iterative refinement)
#endif
  bool factorized = false;
};

SparseLu::SparseLu(SparseBackend backend) : backend_(available(backend)), impl_(std::make_unique<Impl>()) {}
SparseLu::~SparseLu() = default;
SparseLu::SparseLu(SparseLu&&) noexcept = default;
SparseLu& SparseLu::operator=(SparseLu&&) noexcept = default;

void SparseLu::compute(const Matrix& a) {
  Impl& s = *impl_;
  s.factorized = false;
  Eigen::ComputationInfo info = Eigen::Success;
#if defined(MESHFIT_HAVE_SUITESPARSE)
  if (backend_ == SparseBackend::suitesparse) {
    s.a = a;
    s.umfpack.emplace();
    s.umfpack->compute(s.a);
    info = s.umfpack->info();
  }
#endif
  if (backend_ == SparseBackend::eigen) {
    s.eigen.emplace();
    s.eigen->compute(a);
    info = s.eigen->info();
  }
  if (info != Eigen::Success) throw SolverError("sparse LU: the matrix is singular");
  s.factorized = true;
}

Eigen::MatrixXd SparseLu::solve(const Eigen::MatrixXd& b) const {
  const Impl& s = *impl_;
  if (!s.factorized) throw SolverError("sparse LU: solve without a factorization");
#if defined(MESHFIT_HAVE_SUITESPARSE)
  if (backend_ == SparseBackend::suitesparse) return finite_or_throw(s.umfpack->solve(b), "sparse LU");
#endif
  return finite_or_throw(s.eigen->solve(b), "sparse LU");
}

}  // namespace meshfit
