#include "meshfit/fit/multilevel_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include <Eigen/SparseLU>

namespace meshfit {

namespace {

using Matrix = MultilevelSolver::Matrix;
using Vector = Eigen::VectorXd;
using Block = MultilevelSolver::Block;

struct Level {
  Matrix a;
  Vector inv_diagonal;
  std::int32_t n_coarse = 0;  //!< unknowns of the next level (0 at the coarsest)
  //! Smoothed-aggregation prolongation P (the restriction P^T is applied from it, by rows).
  Matrix prolong;
};

//! An empty compressed row-major matrix whose index arrays the caller fills: outer[0] = 0, and
//! storage for `capacity` entries (resizeNonZeros to the final count when done).
Matrix compressed(Eigen::Index rows, Eigen::Index cols, Eigen::Index capacity) {
  Matrix m(rows, cols);
  m.resizeNonZeros(capacity);
  m.outerIndexPtr()[0] = 0;
  return m;
}

//! Greedy aggregation on the matrix graph: a vertex whose neighbours are all free starts an
//! aggregate of itself and them; every vertex left joins the neighbouring aggregate it is most
//! strongly coupled to, or starts its own when it has none.
std::vector<std::int32_t> aggregate(const Matrix& a, std::int32_t& n_aggregates) {
  const auto n = static_cast<std::int32_t>(a.rows());
  std::vector<std::int32_t> agg(static_cast<std::size_t>(n), -1);
  n_aggregates = 0;
  for (std::int32_t i = 0; i < n; ++i) {
    if (agg[static_cast<std::size_t>(i)] >= 0) continue;
    bool free = true;
    for (Matrix::InnerIterator it(a, i); it && free; ++it)
      if (it.col() != i && agg[static_cast<std::size_t>(it.col())] >= 0) free = false;
    if (!free) continue;
    agg[static_cast<std::size_t>(i)] = n_aggregates;
    for (Matrix::InnerIterator it(a, i); it; ++it) agg[static_cast<std::size_t>(it.col())] = n_aggregates;
    ++n_aggregates;
  }
  std::vector<std::int32_t> joined = agg;
  for (std::int32_t i = 0; i < n; ++i) {
    if (agg[static_cast<std::size_t>(i)] >= 0) continue;
    double strongest = 0;
    for (Matrix::InnerIterator it(a, i); it; ++it)
      if (it.col() != i && agg[static_cast<std::size_t>(it.col())] >= 0 && std::abs(it.value()) > strongest)
        strongest = std::abs(it.value()), joined[static_cast<std::size_t>(i)] = agg[static_cast<std::size_t>(it.col())];
    if (joined[static_cast<std::size_t>(i)] < 0) joined[static_cast<std::size_t>(i)] = n_aggregates++;
  }
  return joined;
}

//! P = (I - w D^-1 A) P0, w = 2/3, P0 the aggregates' indicator, written row by row: row i holds
//! agg[i] with 1 and agg[j] with -w a_ij / a_ii for each entry of A's row, those of one aggregate
//! summed in that order (as a triplet list would sum them).
Matrix smoothed_prolongation(const Matrix& a, const Vector& inv_diagonal, const std::vector<std::int32_t>& agg,
                             std::int32_t n_coarse) {
  constexpr double w = 2.0 / 3.0;
  const Eigen::Index n = a.rows();
  Matrix p = compressed(n, n_coarse, a.nonZeros() + n);
  int* p_outer = p.outerIndexPtr();
  int* p_inner = p.innerIndexPtr();
  double* p_value = p.valuePtr();
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  std::vector<std::pair<std::int32_t, double>> row;
  int nnz = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    row.assign(1, {agg[static_cast<std::size_t>(i)], 1.0});
    for (int e = outer[i]; e < outer[i + 1]; ++e)
      row.emplace_back(agg[static_cast<std::size_t>(inner[e])], -w * inv_diagonal[i] * value[e]);
    // Stable insertion sort by column (rows are short).
    for (std::size_t k = 1; k < row.size(); ++k)
      for (std::size_t q = k; q > 0 && row[q - 1].first > row[q].first; --q) std::swap(row[q - 1], row[q]);
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k > 0 && row[k].first == row[k - 1].first) {
        p_value[nnz - 1] += row[k].second;
        continue;
      }
      p_inner[nnz] = row[k].first;
      p_value[nnz] = row[k].second;
      ++nnz;
    }
    p_outer[i + 1] = nnz;
  }
  p.resizeNonZeros(nnz);
  return p;
}

//! The Galerkin coarse operator P^T A P, one coarse row at a time: row K of P^T A as a sparse row
//! over the fine unknowns (from P^T's row K, the transpose of P by a counting sort), then times P.
Matrix galerkin_product(const Matrix& a, const Matrix& p) {
  const auto n = static_cast<std::int32_t>(a.rows());
  const auto n_coarse = static_cast<std::int32_t>(p.cols());
  const int* p_outer = p.outerIndexPtr();
  const int* p_inner = p.innerIndexPtr();
  const double* p_value = p.valuePtr();
  // P^T by rows: fine rows in increasing order within each coarse row.
  std::vector<std::int32_t> t_outer(static_cast<std::size_t>(n_coarse) + 1, 0), t_inner(static_cast<std::size_t>(p.nonZeros()));
  std::vector<double> t_value(t_inner.size());
  for (int e = 0; e < p_outer[n]; ++e) ++t_outer[static_cast<std::size_t>(p_inner[e]) + 1];
  for (std::int32_t k = 0; k < n_coarse; ++k) t_outer[static_cast<std::size_t>(k) + 1] += t_outer[static_cast<std::size_t>(k)];
  {
    std::vector<std::int32_t> fill(t_outer.begin(), t_outer.end() - 1);
    for (std::int32_t i = 0; i < n; ++i)
      for (int e = p_outer[i]; e < p_outer[i + 1]; ++e) {
        const auto at = static_cast<std::size_t>(fill[static_cast<std::size_t>(p_inner[e])]++);
        t_inner[at] = i;
        t_value[at] = p_value[e];
      }
  }
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  // Sparse accumulators: over the fine unknowns (row K of P^T A) and the coarse ones (of P^T A P).
  std::vector<double> fine_sum(static_cast<std::size_t>(n)), coarse_sum(static_cast<std::size_t>(n_coarse));
  std::vector<std::int32_t> fine_mark(static_cast<std::size_t>(n), -1), coarse_mark(static_cast<std::size_t>(n_coarse), -1);
  std::vector<std::int32_t> fine_cols, coarse_cols;
  Eigen::Index capacity = 8 * static_cast<Eigen::Index>(n_coarse) + 64;
  Matrix c = compressed(n_coarse, n_coarse, capacity);
  Eigen::Index nnz = 0;
  for (std::int32_t k = 0; k < n_coarse; ++k) {
    fine_cols.clear();
    for (std::int32_t t = t_outer[static_cast<std::size_t>(k)]; t < t_outer[static_cast<std::size_t>(k) + 1]; ++t) {
      const std::int32_t i = t_inner[static_cast<std::size_t>(t)];
      const double pik = t_value[static_cast<std::size_t>(t)];
      for (int e = outer[i]; e < outer[i + 1]; ++e) {
        const auto j = static_cast<std::size_t>(inner[e]);
        if (fine_mark[j] != k) fine_mark[j] = k, fine_sum[j] = 0.0, fine_cols.push_back(inner[e]);
        fine_sum[j] += pik * value[e];
      }
    }
    coarse_cols.clear();
    for (const std::int32_t j : fine_cols) {
      const double s = fine_sum[static_cast<std::size_t>(j)];
      for (int e = p_outer[j]; e < p_outer[j + 1]; ++e) {
        const auto l = static_cast<std::size_t>(p_inner[e]);
        if (coarse_mark[l] != k) coarse_mark[l] = k, coarse_sum[l] = 0.0, coarse_cols.push_back(p_inner[e]);
        coarse_sum[l] += s * p_value[e];
      }
    }
    std::sort(coarse_cols.begin(), coarse_cols.end());
    if (nnz + static_cast<Eigen::Index>(coarse_cols.size()) > capacity) {
      capacity = 2 * capacity + static_cast<Eigen::Index>(coarse_cols.size());
      c.resizeNonZeros(capacity);  // keeps the entries written so far
    }
    for (const std::int32_t l : coarse_cols) {
      c.innerIndexPtr()[nnz] = l;
      c.valuePtr()[nnz] = coarse_sum[static_cast<std::size_t>(l)];
      ++nnz;
    }
    c.outerIndexPtr()[k + 1] = static_cast<int>(nnz);
  }
  c.resizeNonZeros(nnz);
  return c;
}

//! A block of the solve's scratch memory as an n by 2 row-major matrix.
using View = Eigen::Map<Block>;

//! One Gauss-Seidel sweep on A z = r for both columns at once, forward or backward.
void gauss_seidel(const Level& l, const View& r, View& z, bool forward) {
  const Eigen::Index n = l.a.rows();
  const int* outer = l.a.outerIndexPtr();
  const int* inner = l.a.innerIndexPtr();
  const double* value = l.a.valuePtr();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index i = forward ? k : n - 1 - k;
    double s0 = r(i, 0), s1 = r(i, 1);
    for (int e = outer[i]; e < outer[i + 1]; ++e) {
      const int j = inner[e];
      if (j == i) continue;
      s0 -= value[e] * z(j, 0);
      s1 -= value[e] * z(j, 1);
    }
    z(i, 0) = s0 * l.inv_diagonal[i];
    z(i, 1) = s1 * l.inv_diagonal[i];
  }
}

//! The forward sweep from z = 0 (z need not be cleared): only the entries left of the diagonal
//! (rows are sorted) meet non-zero values; the same result as gauss_seidel on a zero z.
void gauss_seidel_from_zero(const Level& l, const View& r, View& z) {
  const Eigen::Index n = l.a.rows();
  const int* outer = l.a.outerIndexPtr();
  const int* inner = l.a.innerIndexPtr();
  const double* value = l.a.valuePtr();
  for (Eigen::Index i = 0; i < n; ++i) {
    double s0 = r(i, 0), s1 = r(i, 1);
    for (int e = outer[i]; e < outer[i + 1] && inner[e] < i; ++e) {
      s0 -= value[e] * z(inner[e], 0);
      s1 -= value[e] * z(inner[e], 1);
    }
    z(i, 0) = s0 * l.inv_diagonal[i];
    z(i, 1) = s1 * l.inv_diagonal[i];
  }
}

//! Scratch memory of this thread's solves, kept for the next solve (up to `kept_scratch` doubles):
//! on this VM every fresh 4 KiB page costs a fault of about 12 us, more than the arithmetic that
//! fills it, and glibc returns large freed buffers to the system. \pre solves on one thread do not
//! nest (a solve runs no TBB algorithm, so no task is stolen into it).
std::vector<double>& scratch() {
  thread_local std::vector<double> memory;
  return memory;
}
constexpr std::size_t kept_scratch = std::size_t{1} << 21;  // 16 MiB

}  // namespace

struct MultilevelSolver::Hierarchy {
  std::deque<Level> levels;  //!< a deque: Eigen 3.4's sparse matrices copy where a vector would move them
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> coarsest;
  bool ok = true;

  //! Doubles of a cycle's scratch: per level, the coarse right-hand side and correction and the
  //! second visit's.
  std::size_t cycle_scratch() const {
    std::size_t total = 0;
    for (std::size_t l = 0; l + 1 < levels.size(); ++l) total += 8 * static_cast<std::size_t>(levels[l].n_coarse);
    return total;
  }

  //! z = W-cycle approximation of A_l^{-1} r, using `work` (cycle_scratch() doubles from level l
  //! on): the next level is visited twice unless it is the coarsest (solved exactly), which on the
  //! issue benchmark's patch took BiCGSTAB from 8 to 6 iterations for 5 % fewer instructions.
  void cycle(std::size_t l, const View& r, View& z, double* work) const {
    const Level& lv = levels[l];
    if (l + 1 == levels.size()) {
      const Eigen::MatrixX2d zc = coarsest.solve(Eigen::MatrixX2d(r));
      z = zc;
      return;
    }
    gauss_seidel_from_zero(lv, r, z);
    // Coarse right-hand side P^T (r - A z), the residual's rows scattered through P's rows.
    View rc(work, lv.n_coarse, 2), zc(work + 2 * static_cast<std::size_t>(lv.n_coarse), lv.n_coarse, 2);
    rc.setZero();
    {
      const int* outer = lv.a.outerIndexPtr();
      const int* inner = lv.a.innerIndexPtr();
      const double* value = lv.a.valuePtr();
      const int* p_outer = lv.prolong.outerIndexPtr();
      const int* p_inner = lv.prolong.innerIndexPtr();
      const double* p_value = lv.prolong.valuePtr();
      for (Eigen::Index i = 0; i < lv.a.rows(); ++i) {
        double s0 = 0, s1 = 0;
        for (int e = outer[i]; e < outer[i + 1]; ++e) s0 += value[e] * z(inner[e], 0), s1 += value[e] * z(inner[e], 1);
        const double r0 = r(i, 0) - s0, r1 = r(i, 1) - s1;
        for (int e = p_outer[i]; e < p_outer[i + 1]; ++e) rc(p_inner[e], 0) += p_value[e] * r0, rc(p_inner[e], 1) += p_value[e] * r1;
      }
    }
    double* next = work + 8 * static_cast<std::size_t>(lv.n_coarse);
    cycle(l + 1, rc, zc, next);
    if (l + 2 < levels.size()) {
      View rc2(work + 4 * static_cast<std::size_t>(lv.n_coarse), lv.n_coarse, 2), zc2(work + 6 * static_cast<std::size_t>(lv.n_coarse), lv.n_coarse, 2);
      rc2 = rc;
      rc2.noalias() -= levels[l + 1].a * zc;
      cycle(l + 1, rc2, zc2, next);
      zc += zc2;
    }
    z.noalias() += lv.prolong * zc;
    gauss_seidel(lv, r, z, false);
  }
};

MultilevelSolver::MultilevelSolver(const Matrix& a, const MultilevelOptions& options) : MultilevelSolver(Matrix(a), options) {}

MultilevelSolver::MultilevelSolver(Matrix&& a_in, const MultilevelOptions& options)
    : h_(std::make_unique<Hierarchy>()), options_(options) {
  // Eigen 3.4's sparse matrices have no move operations: they are swapped, not copied.
  Matrix a;
  a.swap(a_in);
  a.makeCompressed();
  for (;;) {
    Level& l = h_->levels.emplace_back();
    l.a.swap(a);
    l.inv_diagonal = l.a.diagonal();
    for (Eigen::Index i = 0; i < l.inv_diagonal.size(); ++i) {
      if (l.inv_diagonal[i] == 0 || !std::isfinite(l.inv_diagonal[i])) h_->ok = false;
      l.inv_diagonal[i] = 1.0 / l.inv_diagonal[i];
    }
    std::vector<std::int32_t> agg;  // coarse unknown of each unknown; empty: the coarsest level
    if (l.a.rows() > options_.coarsest_size) {
      agg = aggregate(l.a, l.n_coarse);
      // A graph that does not coarsen (no edges) is solved directly.
      if (l.n_coarse * 10 > l.a.rows() * 9) agg.clear(), l.n_coarse = 0;
    }
    if (agg.empty()) {
      h_->coarsest.compute(Eigen::SparseMatrix<double>(l.a));
      if (h_->coarsest.info() != Eigen::Success) h_->ok = false;
      break;
    }
    Matrix p = smoothed_prolongation(l.a, l.inv_diagonal, agg, l.n_coarse);
    l.prolong.swap(p);
    Matrix coarse = galerkin_product(l.a, l.prolong);
    a.swap(coarse);
  }
}

MultilevelSolver::~MultilevelSolver() = default;
MultilevelSolver::MultilevelSolver(MultilevelSolver&&) noexcept = default;
MultilevelSolver& MultilevelSolver::operator=(MultilevelSolver&&) noexcept = default;

int MultilevelSolver::levels() const { return static_cast<int>(h_->levels.size()); }
const MultilevelSolver::Matrix& MultilevelSolver::matrix() const { return h_->levels.front().a; }

bool MultilevelSolver::solve(const Eigen::MatrixX2d& b, Eigen::MatrixX2d& x, double tolerance) const {
  iterations_ = 0;
  if (!h_->ok) return false;
  const Matrix& a = h_->levels.front().a;
  const Eigen::Index n = a.rows();
  // Scratch: x, r (s in place), r0, p, v, y (z in place), t, then the V-cycle's.
  std::vector<double>& memory = scratch();
  const std::size_t need = 14 * static_cast<std::size_t>(n) + h_->cycle_scratch();
  if (memory.size() < need) memory = std::vector<double>(need);
  double* at = memory.data();
  auto take = [&] {
    View m(at, n, 2);
    at += 2 * n;
    return m;
  };
  View xb = take(), r = take(), r0 = take(), p = take(), v = take(), y = take(), t = take();
  double* work = at;
  // Right-preconditioned BiCGSTAB on both columns at once, each with its own scalars; a column
  // that has converged (or broken down) stops moving.
  using Row = Eigen::Array<double, 1, 2>;
  auto dot = [](const auto& f, const auto& g) -> Row { return f.cwiseProduct(g).colwise().sum().array(); };
  auto norm = [](const auto& f) -> Row { return f.colwise().norm().array(); };
  xb = x;
  const Row goal = tolerance * norm(b);
  r = b;
  r.noalias() -= a * xb;
  Eigen::Array<bool, 1, 2> active = norm(r) > goal;
  r0 = r;
  p.setZero();
  v.setZero();
  Row rho = Row::Ones(), alpha = Row::Ones(), omega = Row::Ones();
  int it = 0;
  for (; it < options_.max_iterations && active.any(); ++it) {
    const Row rho_next = dot(r0, r);
    Row beta = Row::Zero();
    for (int c = 0; c < 2; ++c) {
      if (active[c] && (rho_next[c] == 0 || omega[c] == 0)) active[c] = false;
      if (active[c]) beta[c] = (rho_next[c] / rho[c]) * (alpha[c] / omega[c]);
    }
    if (!active.any()) break;
    rho = rho_next;
    p = r + (p - v * omega.matrix().asDiagonal()) * beta.matrix().asDiagonal();
    h_->cycle(0, p, y, work);
    v.noalias() = a * y;
    const Row r0v = dot(r0, v);
    for (int c = 0; c < 2; ++c) {
      if (active[c] && r0v[c] == 0) active[c] = false;
      alpha[c] = active[c] ? rho[c] / r0v[c] : 0.0;
    }
    // s = r - alpha v, kept in r.
    r -= v * alpha.matrix().asDiagonal();
    xb += y * alpha.matrix().asDiagonal();
    const Eigen::Array<bool, 1, 2> s_done = norm(r) <= goal;
    for (int c = 0; c < 2; ++c)
      if (s_done[c]) active[c] = false;
    if (!active.any()) break;
    h_->cycle(0, r, y, work);  // z = M s, kept in y
    t.noalias() = a * y;
    const Row tt = t.colwise().squaredNorm().array(), ts = dot(t, r);
    for (int c = 0; c < 2; ++c) {
      omega[c] = active[c] && tt[c] > 0 ? ts[c] / tt[c] : 0.0;
      if (!active[c]) continue;  // a column whose s met the goal keeps s as its residual
      xb.col(c) += omega[c] * y.col(c);
      r.col(c) -= omega[c] * t.col(c);
    }
    active = active && (norm(r) > goal);
  }
  iterations_ = it + 1;
  const bool finite = xb.allFinite();
  if (finite) x = xb;
  if (memory.size() > kept_scratch) std::vector<double>().swap(memory);
  if (!finite) return false;
  return (norm(b - a * x) <= goal * 1.0001 + 1e-300).all();
}

}  // namespace meshfit
