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

namespace meshfit {
namespace {

constexpr bool with_suitesparse =
#if defined(MESHFIT_HAVE_SUITESPARSE)
    true;
#else
    false;
#endif

template <class Backend>
Backend available(Backend backend) {
  if (!has_backend(backend)) throw SolverError(std::string("sparse solver: this build has no ") + backend_name(backend) + " backend");
  return backend;
}

Eigen::MatrixXd finite_or_throw(Eigen::MatrixXd x, const char* what) {
  if (!x.allFinite()) throw SolverError(std::string(what) + ": the solution is not finite");
  return x;
}

}  // namespace

CholeskyBackend default_cholesky_backend() { return CholeskyBackend::supernodal; }
LuBackend default_lu_backend() { return with_suitesparse ? LuBackend::umfpack : LuBackend::eigen; }
bool has_backend(CholeskyBackend backend) { return backend != CholeskyBackend::cholmod || with_suitesparse; }
bool has_backend(LuBackend backend) { return backend != LuBackend::umfpack || with_suitesparse; }

const char* backend_name(CholeskyBackend backend) {
  switch (backend) {
    case CholeskyBackend::supernodal: return "supernodal";
    case CholeskyBackend::eigen: return "eigen";
    case CholeskyBackend::cholmod: break;
  }
  return "cholmod";
}

const char* backend_name(LuBackend backend) { return backend == LuBackend::umfpack ? "umfpack" : "eigen"; }

// The backend's factorization, made by `analyze`.
struct SparseCholesky::Impl {
  std::optional<SupernodalCholesky> supernodal;
  std::optional<Eigen::SimplicialLLT<Matrix, Eigen::Lower>> eigen;
#if defined(MESHFIT_HAVE_SUITESPARSE)
  std::optional<Eigen::CholmodSupernodalLLT<Matrix, Eigen::Lower>> cholmod;
#endif
  bool analyzed = false;
  bool factorized = false;
  const std::atomic<bool>* cancel = nullptr;
};

SparseCholesky::SparseCholesky(CholeskyBackend backend) : backend_(available(backend)), impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

bool SparseCholesky::analyzed() const { return impl_->analyzed; }
void SparseCholesky::set_cancel(const std::atomic<bool>* flag) {
  impl_->cancel = flag;
  if (impl_->supernodal) impl_->supernodal->set_cancel(flag);
}
bool SparseCholesky::factorized() const { return impl_->factorized; }

void SparseCholesky::analyze(const Matrix& lower) {
  Impl& s = *impl_;
  s.analyzed = s.factorized = false;
  switch (backend_) {
    case CholeskyBackend::supernodal:
      s.supernodal.emplace().analyze_pattern(lower);
      s.supernodal->set_cancel(s.cancel);
      break;
    case CholeskyBackend::eigen:
      s.eigen.emplace().analyzePattern(lower);
      break;
    case CholeskyBackend::cholmod:
#if defined(MESHFIT_HAVE_SUITESPARSE)
      s.cholmod.emplace();
      s.cholmod->cholmod().print = 0;  // failures are reported by SolverError, not on stdout
      s.cholmod->analyzePattern(lower);
      if (s.cholmod->info() != Eigen::Success) throw SolverError("sparse Cholesky: CHOLMOD's analysis failed");
#endif
      break;
  }
  s.analyzed = true;
}

void SparseCholesky::factorize(const Matrix& lower) {
  Impl& s = *impl_;
  if (!s.analyzed) analyze(lower);
  s.factorized = false;
  bool ok = false;
  switch (backend_) {
    case CholeskyBackend::supernodal:
      ok = s.supernodal->factorize(lower);
      break;
    case CholeskyBackend::eigen:
      s.eigen->factorize(lower);
      ok = s.eigen->info() == Eigen::Success;
      break;
    case CholeskyBackend::cholmod:
#if defined(MESHFIT_HAVE_SUITESPARSE)
      s.cholmod->factorize(lower);
      ok = s.cholmod->info() == Eigen::Success;
#endif
      break;
  }
  if (!ok) throw SolverError("sparse Cholesky: the matrix is not positive definite");
  s.factorized = true;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& b) const {
  const Impl& s = *impl_;
  if (!s.factorized) throw SolverError("sparse Cholesky: solve without a factorization");
  switch (backend_) {
    case CholeskyBackend::supernodal: return finite_or_throw(s.supernodal->solve(b), "sparse Cholesky");
    case CholeskyBackend::eigen: return finite_or_throw(s.eigen->solve(b), "sparse Cholesky");
    case CholeskyBackend::cholmod: break;
  }
#if defined(MESHFIT_HAVE_SUITESPARSE)
  return finite_or_throw(s.cholmod->solve(b), "sparse Cholesky");
#else
  throw SolverError("sparse Cholesky: this build has no cholmod backend");
#endif
}

struct SparseLu::Impl {
  std::optional<Eigen::SparseLU<Matrix, Eigen::COLAMDOrdering<int>>> eigen;
#if defined(MESHFIT_HAVE_SUITESPARSE)
  std::optional<Eigen::UmfPackLU<Matrix>> umfpack;
  Matrix a;  //!< the factorized matrix: UmfPackLU refers to it in its solves (iterative refinement)
#endif
  bool factorized = false;
};

SparseLu::SparseLu(LuBackend backend) : backend_(available(backend)), impl_(std::make_unique<Impl>()) {}
SparseLu::~SparseLu() = default;
SparseLu::SparseLu(SparseLu&&) noexcept = default;
SparseLu& SparseLu::operator=(SparseLu&&) noexcept = default;

void SparseLu::compute(const Matrix& a) {
  Impl& s = *impl_;
  s.factorized = false;
  bool ok = false;
  if (backend_ == LuBackend::eigen) {
    s.eigen.emplace().compute(a);
    ok = s.eigen->info() == Eigen::Success;
  }
#if defined(MESHFIT_HAVE_SUITESPARSE)
  if (backend_ == LuBackend::umfpack) {
    s.a = a;
    s.a.makeCompressed();
    s.umfpack.emplace().compute(s.a);
    ok = s.umfpack->info() == Eigen::Success;
  }
#endif
  if (!ok) throw SolverError("sparse LU: the matrix is singular");
  s.factorized = true;
}

Eigen::MatrixXd SparseLu::solve(const Eigen::MatrixXd& b) const {
  const Impl& s = *impl_;
  if (!s.factorized) throw SolverError("sparse LU: solve without a factorization");
#if defined(MESHFIT_HAVE_SUITESPARSE)
  if (backend_ == LuBackend::umfpack) return finite_or_throw(s.umfpack->solve(b), "sparse LU");
#endif
  return finite_or_throw(s.eigen->solve(b), "sparse LU");
}

}  // namespace meshfit
