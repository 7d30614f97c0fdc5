#include "meshfit/fit/multilevel_solver.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/SparseLU>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include "meshfit/fit/parallel_rows.h"

namespace meshfit {

namespace {

using Matrix = MultilevelSolver::Matrix;
using Vector = Eigen::VectorXd;

struct Level {
  Matrix a;
  Vector inv_diagonal;
  //! Per row, the end of its entries left of the diagonal and the start of those right of it (rows
  //! are sorted), so that the sweeps skip the diagonal without a test per entry.
  std::vector<int> lower_end, upper_begin;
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
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  std::vector<int> slot(static_cast<std::size_t>(n) + 1);
  for (Eigen::Index i = 0; i <= n; ++i) slot[static_cast<std::size_t>(i)] = outer[i] + static_cast<int>(i);
  Matrix p(n, n_coarse);
  // Row i as (column, value) pairs, stably insertion-sorted by column (rows are short).
  auto fill_row = [&](std::size_t row, int* p_inner, double* p_value) {
    const auto i = static_cast<Eigen::Index>(row);
    const int length = outer[i + 1] - outer[i] + 1;
    p_inner[0] = agg[static_cast<std::size_t>(i)];
    p_value[0] = 1.0;
    for (int e = outer[i], k = 1; e < outer[i + 1]; ++e, ++k) {
      int q = k;
      const int col = agg[static_cast<std::size_t>(inner[e])];
      const double v = -w * inv_diagonal[i] * value[e];
      for (; q > 0 && p_inner[q - 1] > col; --q) p_inner[q] = p_inner[q - 1], p_value[q] = p_value[q - 1];
      p_inner[q] = col;
      p_value[q] = v;
    }
    // Entries of one column summed in order.
    int nnz = 0;
    for (int k = 0; k < length; ++k) {
      if (k > 0 && p_inner[k] == p_inner[nnz - 1]) {
        p_value[nnz - 1] += p_value[k];
        continue;
      }
      p_inner[nnz] = p_inner[k];
      p_value[nnz] = p_value[k];
      ++nnz;
    }
    return nnz;
  };
  detail::fill_rows_in_parallel(p, slot, [&] { return fill_row; });
  return p;
}

//! One row at a time of a sparse sum over `size` columns: add(col, v) sums into a dense array and
//! lists each column the first time the row meets it. Branch-free (no misprediction per entry):
//! the column is written always and kept by advancing the count only when new, so the list has a
//! spare slot for the write after a row has met every column.
class RowAccumulator {
 public:
  explicit RowAccumulator(std::size_t size) : sum_(size), mark_(size, -1), cols_(size + 1) {}
  void start(std::int32_t row) { row_ = row, count_ = 0; }
  void add(std::int32_t col, double v) {
    const auto j = static_cast<std::size_t>(col);
    const bool fresh = mark_[j] != row_;
    mark_[j] = row_;
    cols_[count_] = col;
    count_ += fresh;
    sum_[j] = (fresh ? 0.0 : sum_[j]) + v;
  }
  //! The columns met in this row, in the order met.
  std::span<std::int32_t> cols() { return {cols_.data(), count_}; }
  double sum(std::int32_t col) const { return sum_[static_cast<std::size_t>(col)]; }

 private:
  std::vector<double> sum_;
  std::vector<std::int32_t> mark_, cols_;
  std::int32_t row_ = -1;
  std::size_t count_ = 0;
};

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
  // The coarse rows in a fixed number of chunks, each with its own sparse accumulators over the
  // fine unknowns (row K of P^T A) and the coarse ones (of P^T A P); a row's arithmetic is the
  // same in any chunk, and the chunks are joined in order.
  struct Chunk {
    std::vector<std::int32_t> cols;
    std::vector<double> values;
    std::vector<int> row_end;  //!< per row of the chunk, the end of its entries in cols
  };
  // 64 coarse rows or more per chunk: the second level (182 rows on issue 6's patch) in two.
  const std::int32_t n_chunks = std::clamp<std::int32_t>(n_coarse / 64, 1, 8);
  std::vector<Chunk> chunks(static_cast<std::size_t>(n_chunks));
  auto rows_of = [&](std::int32_t q) { return static_cast<std::int32_t>(static_cast<std::int64_t>(n_coarse) * q / n_chunks); };
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(std::int32_t{0}, n_chunks, [&](std::int32_t q) {
      Chunk& out = chunks[static_cast<std::size_t>(q)];
      // Row K of P^T A over the fine unknowns, then of P^T A P over the coarse ones.
      RowAccumulator fine(static_cast<std::size_t>(n)), coarse(static_cast<std::size_t>(n_coarse));
      out.cols.reserve(static_cast<std::size_t>(8 * (rows_of(q + 1) - rows_of(q))));
      out.values.reserve(out.cols.capacity());
      for (std::int32_t k = rows_of(q); k < rows_of(q + 1); ++k) {
        fine.start(k);
        for (std::int32_t t = t_outer[static_cast<std::size_t>(k)]; t < t_outer[static_cast<std::size_t>(k) + 1]; ++t) {
          const std::int32_t i = t_inner[static_cast<std::size_t>(t)];
          const double pik = t_value[static_cast<std::size_t>(t)];
          for (int e = outer[i]; e < outer[i + 1]; ++e) fine.add(inner[e], pik * value[e]);
        }
        coarse.start(k);
        for (const std::int32_t j : fine.cols()) {
          const double s = fine.sum(j);
          for (int e = p_outer[j]; e < p_outer[j + 1]; ++e) coarse.add(p_inner[e], s * p_value[e]);
        }
        const std::span<std::int32_t> cols = coarse.cols();
        std::sort(cols.begin(), cols.end());
        for (const std::int32_t l : cols) {
          out.cols.push_back(l);
          out.values.push_back(coarse.sum(l));
        }
        out.row_end.push_back(static_cast<int>(out.cols.size()));
      }
    });
  });
  Eigen::Index total = 0;
  for (const Chunk& ch : chunks) total += static_cast<Eigen::Index>(ch.cols.size());
  Matrix c = compressed(n_coarse, n_coarse, total);
  int nnz = 0;
  std::int32_t k = 0;
  for (const Chunk& ch : chunks) {
    std::copy(ch.cols.begin(), ch.cols.end(), c.innerIndexPtr() + nnz);
    std::copy(ch.values.begin(), ch.values.end(), c.valuePtr() + nnz);
    for (const int end : ch.row_end) c.outerIndexPtr()[++k] = nnz + end;
    nnz += static_cast<int>(ch.cols.size());
  }
  return c;
}

//! A vector of the solve's scratch memory.
using View = Eigen::Map<Vector>;

//! One backward Gauss-Seidel sweep on A z = r. With `product`, also A z of the swept z: row i's
//! r_i minus its terms left of the diagonal (still the old z) is kept during the sweep, and A z is
//! that plus the same terms with the new z, so a pass over the left half of each row instead of a
//! product with A (the BiCGSTAB iteration's products, to rounding).
void gauss_seidel_backward(const Level& l, const View& r, View& z, double* product) {
  const Eigen::Index n = l.a.rows();
  const int* outer = l.a.outerIndexPtr();
  const int* inner = l.a.innerIndexPtr();
  const double* value = l.a.valuePtr();
  const int* lower_end = l.lower_end.data();
  const int* upper_begin = l.upper_begin.data();
  double* zp = z.data();
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    double s = r[i];
    for (int e = outer[i]; e < lower_end[i]; ++e) s -= value[e] * zp[inner[e]];
    if (product) product[i] = s;
    for (int e = upper_begin[i]; e < outer[i + 1]; ++e) s -= value[e] * zp[inner[e]];
    zp[i] = s * l.inv_diagonal[i];
  }
  if (!product) return;
  for (Eigen::Index i = 0; i < n; ++i) {
    double s = product[i];
    for (int e = outer[i]; e < lower_end[i]; ++e) s += value[e] * zp[inner[e]];
    product[i] = s;
  }
}

//! The forward sweep from z = 0 (z need not be cleared): only the entries left of the diagonal
//! meet non-zero values; the same result as a full forward sweep on a zero z.
void gauss_seidel_from_zero(const Level& l, const View& r, View& z) {
  const Eigen::Index n = l.a.rows();
  const int* outer = l.a.outerIndexPtr();
  const int* inner = l.a.innerIndexPtr();
  const double* value = l.a.valuePtr();
  const int* lower_end = l.lower_end.data();
  double* zp = z.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    double s = r[i];
    for (int e = outer[i]; e < lower_end[i]; ++e) s -= value[e] * zp[inner[e]];
    zp[i] = s * l.inv_diagonal[i];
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
    for (std::size_t l = 0; l + 1 < levels.size(); ++l) total += 4 * static_cast<std::size_t>(levels[l].n_coarse);
    return total;
  }

  //! z = W-cycle approximation of A_l^{-1} r, using `work` (cycle_scratch() doubles from level l
  //! on): the next level is visited twice unless it is the coarsest (solved exactly), which on the
  //! issue benchmark's patch took BiCGSTAB from 8 to 6 iterations for 5 % fewer instructions.
  //! With `product` (A_l's rows), also A_l z there.
  void cycle(std::size_t l, const View& r, View& z, double* work, double* product = nullptr) const {
    const Level& lv = levels[l];
    if (l + 1 == levels.size()) {
      z = coarsest.solve(r);
      if (product) View(product, z.size()).noalias() = lv.a * z;
      return;
    }
    gauss_seidel_from_zero(lv, r, z);
    // Coarse right-hand side P^T (r - A z), the residual's rows scattered through P's rows. After
    // the sweep from zero, row i's entries left of the diagonal and the diagonal cancel r_i (to
    // rounding), so the residual is minus the entries right of it times z: half the row.
    const auto nc = static_cast<std::size_t>(lv.n_coarse);
    View rc(work, lv.n_coarse), zc(work + nc, lv.n_coarse);
    rc.setZero();
    {
      const int* outer = lv.a.outerIndexPtr();
      const int* inner = lv.a.innerIndexPtr();
      const double* value = lv.a.valuePtr();
      const int* upper_begin = lv.upper_begin.data();
      const int* p_outer = lv.prolong.outerIndexPtr();
      const int* p_inner = lv.prolong.innerIndexPtr();
      const double* p_value = lv.prolong.valuePtr();
      const double* zp = z.data();
      double* rcp = rc.data();
      for (Eigen::Index i = 0; i < lv.a.rows(); ++i) {
        double s = 0;
        for (int e = upper_begin[i]; e < outer[i + 1]; ++e) s += value[e] * zp[inner[e]];
        const double res = -s;
        for (int e = p_outer[i]; e < p_outer[i + 1]; ++e) rcp[p_inner[e]] += p_value[e] * res;
      }
    }
    double* next = work + 4 * nc;
    cycle(l + 1, rc, zc, next);
    if (l + 2 < levels.size()) {
      View rc2(work + 2 * nc, lv.n_coarse), zc2(work + 3 * nc, lv.n_coarse);
      rc2 = rc;
      rc2.noalias() -= levels[l + 1].a * zc;
      cycle(l + 1, rc2, zc2, next);
      zc += zc2;
    }
    z.noalias() += lv.prolong * zc;
    gauss_seidel_backward(lv, r, z, product);
  }

  //! Doubles of nested_start's scratch: per level below the finest, its right-hand side, start,
  //! residual and correction.
  std::size_t nested_scratch() const {
    std::size_t total = 0;
    for (std::size_t l = 1; l < levels.size(); ++l) total += 4 * static_cast<std::size_t>(levels[l].a.rows());
    return total;
  }

  //! x = the nested-iteration (full multigrid) approximation of A^-1 b: b restricted to every
  //! level by P^T, the coarsest level solved exactly, and each finer level started from the
  //! prolonged solution of the next and corrected by one cycle. r and z are finest-level scratch,
  //! `work` the cycle's, `nested` nested_scratch() doubles.
  void nested_start(const Vector& b, View& x, View& r, View& z, double* work, double* nested) const {
    const std::size_t n_levels = levels.size();
    std::vector<const double*> bl(n_levels);
    std::vector<double*> xl(n_levels), rl(n_levels), zl(n_levels), wl(n_levels);
    bl[0] = b.data(), xl[0] = x.data(), rl[0] = r.data(), zl[0] = z.data(), wl[0] = work;
    for (std::size_t l = 1; l < n_levels; ++l) {
      const std::size_t n = static_cast<std::size_t>(levels[l].a.rows());
      double* restricted = nested;
      bl[l] = restricted, xl[l] = nested + n, rl[l] = nested + 2 * n, zl[l] = nested + 3 * n;
      nested += 4 * n;
      wl[l] = wl[l - 1] + 4 * static_cast<std::size_t>(levels[l - 1].n_coarse);
      // b_l = P^T b_{l-1}, scattered through P's rows.
      const Level& fine = levels[l - 1];
      std::fill_n(restricted, n, 0.0);
      const int* p_outer = fine.prolong.outerIndexPtr();
      const int* p_inner = fine.prolong.innerIndexPtr();
      const double* p_value = fine.prolong.valuePtr();
      for (Eigen::Index i = 0; i < fine.a.rows(); ++i)
        for (int e = p_outer[i]; e < p_outer[i + 1]; ++e) restricted[p_inner[e]] += p_value[e] * bl[l - 1][i];
    }
    auto view = [&](double* at, std::size_t l) { return View(at, levels[l].a.rows()); };
    {
      View xc = view(xl[n_levels - 1], n_levels - 1);
      xc = coarsest.solve(Eigen::Map<const Vector>(bl[n_levels - 1], levels.back().a.rows()));
    }
    for (std::size_t l = n_levels - 1; l-- > 0;) {
      const Level& lv = levels[l];
      View xf = view(xl[l], l), rf = view(rl[l], l), zf = view(zl[l], l);
      xf.noalias() = lv.prolong * view(xl[l + 1], l + 1);
      rf = Eigen::Map<const Vector>(bl[l], lv.a.rows());
      rf.noalias() -= lv.a * xf;
      cycle(l, rf, zf, wl[l]);
      xf += zf;
    }
  }

  //! BiCGSTAB (right-preconditioned by the cycle) on A x = b from the given x (from nested_start's
  //! when `nested`) until |b - A x| <= goal; returns the iterations taken. \pre no solve is running
  //! on this thread.
  int solve_column(const Vector& b, Vector& x, double goal, int max_iterations, bool nested) const;
};

int MultilevelSolver::Hierarchy::solve_column(const Vector& b, Vector& x, double goal, int max_iterations, bool nested) const {
  const Matrix& a = levels.front().a;
  const Eigen::Index n = a.rows();
  // Scratch: x, r (s in place), r0, p, v, y (z in place), t, then the cycle's.
  std::vector<double>& memory = scratch();
  const std::size_t need = 7 * static_cast<std::size_t>(n) + cycle_scratch() + (nested ? nested_scratch() : 0);
  if (memory.size() < need) memory = std::vector<double>(need);
  double* at = memory.data();
  auto take = [&] {
    View m(at, n);
    at += n;
    return m;
  };
  View xb = take(), r = take(), r0 = take(), p = take(), v = take(), y = take(), t = take();
  double* work = at;
  if (nested) nested_start(b, xb, r0, y, work, work + cycle_scratch());
  else xb = x;
  r = b;
  r.noalias() -= a * xb;
  r0 = r;
  p.setZero();
  v.setZero();
  double rho = 1, alpha = 1, omega = 1;
  int it = 0;
  for (bool active = r.norm() > goal; it < max_iterations && active; ++it) {
    const double rho_next = r0.dot(r);
    if (rho_next == 0 || omega == 0) break;
    const double beta = (rho_next / rho) * (alpha / omega);
    rho = rho_next;
    p = r + beta * (p - omega * v);
    cycle(0, p, y, work, v.data());  // and v = A y
    const double r0v = r0.dot(v);
    if (r0v == 0) break;
    alpha = rho / r0v;
    // s = r - alpha v, kept in r.
    r -= alpha * v;
    xb += alpha * y;
    if (r.norm() <= goal) break;
    cycle(0, r, y, work, t.data());  // z = M s, kept in y, and t = A z
    const double tt = t.squaredNorm();
    omega = tt > 0 ? t.dot(r) / tt : 0.0;
    xb += omega * y;
    r -= omega * t;
    active = r.norm() > goal;
  }
  if (xb.allFinite()) x = xb;
  if (memory.size() > kept_scratch) std::vector<double>().swap(memory);
  return it + 1;
}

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
    l.lower_end.resize(static_cast<std::size_t>(l.a.rows()));
    l.upper_begin.resize(static_cast<std::size_t>(l.a.rows()));
    for (Eigen::Index i = 0; i < l.a.rows(); ++i) {
      const int* begin = l.a.innerIndexPtr() + l.a.outerIndexPtr()[i];
      const int* end = l.a.innerIndexPtr() + l.a.outerIndexPtr()[i + 1];
      const int* d = std::lower_bound(begin, end, static_cast<int>(i));
      l.lower_end[static_cast<std::size_t>(i)] = static_cast<int>(d - l.a.innerIndexPtr());
      l.upper_begin[static_cast<std::size_t>(i)] = static_cast<int>(d - l.a.innerIndexPtr()) + (d != end && *d == i ? 1 : 0);
    }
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

bool MultilevelSolver::solve(const Eigen::MatrixX2d& b, Eigen::MatrixX2d& x, double tolerance, Start start) const {
  const bool nested = start == Start::nested;
  iterations_ = 0;
  if (!h_->ok) return false;
  // The two columns are independent solves, run side by side (each the same arithmetic on any
  // thread count). Isolated: a thread waiting for the other column runs no outside task, which
  // could start a solve on this thread's scratch.
  std::array<Vector, 2> column{b.col(0), b.col(1)}, solution{x.col(0), x.col(1)};
  std::array<double, 2> goal{tolerance * column[0].norm(), tolerance * column[1].norm()};
  std::array<int, 2> iterations{0, 0};
  auto run = [&](std::size_t c) { iterations[c] = h_->solve_column(column[c], solution[c], goal[c], options_.max_iterations, nested); };
  tbb::this_task_arena::isolate([&] { tbb::parallel_invoke([&] { run(0); }, [&] { run(1); }); });
  iterations_ = std::max(iterations[0], iterations[1]);
  // solve_column keeps a column's last finite iterate (or its start).
  x.col(0) = solution[0];
  x.col(1) = solution[1];
  const Eigen::MatrixX2d residual = b - h_->levels.front().a * x;
  for (int c = 0; c < 2; ++c)
    if (!(residual.col(c).norm() <= goal[static_cast<std::size_t>(c)] * 1.0001 + 1e-300)) return false;
  return true;
}

}  // namespace meshfit
