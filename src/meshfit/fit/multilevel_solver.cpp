#include "meshfit/fit/multilevel_solver.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <deque>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/SparseLU>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "meshfit/fit/parallel_rows.h"

namespace meshfit {

namespace {

using Matrix = MultilevelSolver::Matrix;

//! A sparse matrix's transpose by rows (compressed row storage of P^T for P).
struct Transpose {
  std::vector<std::int32_t> outer;
  std::vector<std::int32_t> inner;
  std::vector<double> value;
};

//! P^T by rows, by a counting sort of P's entries by column: fine rows in increasing order within
//! each coarse row.
Transpose transpose_of(const MultilevelSolver::Matrix& p) {
  const auto n = static_cast<std::int32_t>(p.rows());
  const auto n_coarse = static_cast<std::int32_t>(p.cols());
  const int* p_outer = p.outerIndexPtr();
  const int* p_inner = p.innerIndexPtr();
  const double* p_value = p.valuePtr();
  Transpose t;
  t.outer.assign(static_cast<std::size_t>(n_coarse) + 1, 0);
  t.inner.resize(static_cast<std::size_t>(p.nonZeros()));
  t.value.resize(t.inner.size());
  for (int e = 0; e < p_outer[n]; ++e) ++t.outer[static_cast<std::size_t>(p_inner[e]) + 1];
  for (std::int32_t k = 0; k < n_coarse; ++k) t.outer[static_cast<std::size_t>(k) + 1] += t.outer[static_cast<std::size_t>(k)];
  std::vector<std::int32_t> fill(t.outer.begin(), t.outer.end() - 1);
  for (std::int32_t i = 0; i < n; ++i)
    for (int e = p_outer[i]; e < p_outer[i + 1]; ++e) {
      const auto at = static_cast<std::size_t>(fill[static_cast<std::size_t>(p_inner[e])]++);
      t.inner[at] = i;
      t.value[at] = p_value[e];
    }
  return t;
}

struct Level {
  //! The level's matrix as built; kept at the finest level only (MultilevelSolver::matrix), the
  //! coarser ones are emptied once the next level is built from them.
  Matrix a;
  std::int32_t n = 0;  //!< unknowns
  //! The sweep layout of A's off-diagonal entries: row i's at [outer[i], outer[i + 1]), first
  //! those whose unknown comes before i in the sweep order (to split[i]), then those after it.
  std::vector<int> outer, split;
  std::vector<std::int32_t> inner;
  std::vector<double> value, diagonal, inv_diagonal;
  //! The sweep order: rows [0, half) and [half, n) in alternation, k then half + k for k = 0, 1,
  //! ... (forward) and the reverse (backward). Two rows apart in the matrix are two dependency
  //! chains that the processor overlaps, where a sweep in the natural order waits for each row's
  //! result before the next (docs/performance.md).
  std::int32_t half = 0;
  //! Per step k: rows k and half + k are neighbours, so they are swept one after the other.
  std::vector<char> coupled;
  std::int32_t n_coarse = 0;  //!< unknowns of the next level (0 at the coarsest)
  //! Smoothed-aggregation prolongation P.
  Matrix prolong;
  //! The restriction P^T by rows (each coarse unknown's fine rows in increasing order), so that a
  //! coarse right-hand side is gathered row by row instead of scattered through P's rows.
  Transpose restriction;
};

//! The sweep layout of l.a (its rows' entries by position in the sweep order, the diagonal apart);
//! returns false when a diagonal entry is zero, missing or not finite. In parallel over the rows
//! (each row's entries in A's order, so the layout does not depend on the chunks): the rows' sizes,
//! their starts, then the rows, each classified without a branch per entry (whether an entry comes
//! before the row in the sweep order is a coin toss for the branch predictor).
bool build_sweep_layout(Level& l) {
  const Matrix& a = l.a;
  const auto n = static_cast<std::int32_t>(a.rows());
  l.n = n;
  l.half = (n + 1) / 2;
  const std::int32_t half = l.half;
  auto position = [half](std::int32_t i) { return i < half ? 2 * i : 2 * (i - half) + 1; };
  const int* a_outer = a.outerIndexPtr();
  const int* a_inner = a.innerIndexPtr();
  const double* a_value = a.valuePtr();
  l.outer.resize(static_cast<std::size_t>(n) + 1);
  l.split.resize(static_cast<std::size_t>(n));
  l.diagonal.resize(static_cast<std::size_t>(n));
  l.inv_diagonal.resize(static_cast<std::size_t>(n));
  // Per row: it meets the other row of its step (k, half + k).
  std::vector<char> meets(static_cast<std::size_t>(n));
  int* outer = l.outer.data();
  double* diagonal = l.diagonal.data();
  double* inv_diagonal = l.inv_diagonal.data();
  std::atomic<bool> ok = true;
  constexpr std::size_t grain = 2048;
  // First each row's off-diagonal count, diagonal and meeting; then the starts; then the rows.
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(tbb::blocked_range<std::int32_t>(0, n, grain), [&](const tbb::blocked_range<std::int32_t>& rows) {
      for (std::int32_t i = rows.begin(); i != rows.end(); ++i) {
        const std::int32_t pi = position(i);
        int count = 0;
        double d = 0;
        bool meet = false;
        for (int e = a_outer[i]; e < a_outer[i + 1]; ++e) {
          const std::int32_t c = a_inner[e];
          count += c != i;
          d += c == i ? a_value[e] : 0.0;
          meet = meet | ((position(c) ^ pi) == 1);
        }
        outer[i + 1] = count;
        meets[static_cast<std::size_t>(i)] = meet ? 1 : 0;
        diagonal[i] = d;
        if (d == 0 || !std::isfinite(d)) ok.store(false, std::memory_order_relaxed);
        inv_diagonal[i] = 1.0 / d;
      }
    });
  });
  outer[0] = 0;
  for (std::int32_t i = 0; i < n; ++i) outer[i + 1] += outer[i];
  l.inner.resize(static_cast<std::size_t>(outer[n]));
  l.value.resize(l.inner.size());
  std::int32_t* inner = l.inner.data();
  double* value = l.value.data();
  int* split = l.split.data();
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(tbb::blocked_range<std::int32_t>(0, n, grain), [&](const tbb::blocked_range<std::int32_t>& rows) {
      // A row's kept entries, one spare slot: each entry is written and kept by advancing the count.
      std::vector<std::int32_t> cols;
      std::vector<double> vals;
      // Row i's entries whose sweep position `keep` accepts, in A's order, written at `at`; their count.
      auto pack = [&](std::int32_t i, int at, auto keep) {
        int kept = 0;
        for (int e = a_outer[i]; e < a_outer[i + 1]; ++e) {
          cols[static_cast<std::size_t>(kept)] = a_inner[e];
          vals[static_cast<std::size_t>(kept)] = a_value[e];
          kept += keep(position(a_inner[e]));
        }
        std::copy_n(cols.data(), kept, inner + at);
        std::copy_n(vals.data(), kept, value + at);
        return kept;
      };
      for (std::int32_t i = rows.begin(); i != rows.end(); ++i) {
        const auto length = static_cast<std::size_t>(a_outer[i + 1] - a_outer[i]) + 1;
        if (cols.size() < length) cols.resize(length), vals.resize(length);
        const std::int32_t pi = position(i);
        split[i] = outer[i] + pack(i, outer[i], [pi](std::int32_t pc) { return pc < pi; });
        pack(i, split[i], [pi](std::int32_t pc) { return pc > pi; });
      }
    });
  });
  // One step's two rows meet: swept one after the other.
  l.coupled.resize(static_cast<std::size_t>(half));
  for (std::int32_t k = 0; k < half; ++k)
    l.coupled[static_cast<std::size_t>(k)] = meets[static_cast<std::size_t>(k)] || (half + k < n && meets[static_cast<std::size_t>(half + k)]);
  return ok.load();
}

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
Matrix smoothed_prolongation(const Matrix& a, const std::vector<double>& inv_diagonal, const std::vector<std::int32_t>& agg,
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
      const double v = -w * inv_diagonal[static_cast<std::size_t>(i)] * value[e];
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
//! over the fine unknowns (from P^T's row K, `pt`), then times P.
Matrix galerkin_product(const Matrix& a, const Matrix& p, const Transpose& pt) {
  const auto n = static_cast<std::int32_t>(a.rows());
  const auto n_coarse = static_cast<std::int32_t>(p.cols());
  const int* p_outer = p.outerIndexPtr();
  const int* p_inner = p.innerIndexPtr();
  const double* p_value = p.valuePtr();
  const std::vector<std::int32_t>& t_outer = pt.outer;
  const std::vector<std::int32_t>& t_inner = pt.inner;
  const std::vector<double>& t_value = pt.value;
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
  // 64 coarse rows or more per chunk: the second level (182 rows on a 141 x 141 grid) in two.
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

//! The solve's vectors hold both columns side by side: unknown i's pair (column 0, column 1) at
//! 2i and 2i + 1, so that one pass over a matrix's entries serves both (one two-wide multiply-add
//! per entry).
using Pair = Eigen::Array2d;
inline Pair pair_at(const double* v, std::int32_t i) { return Eigen::Map<const Pair>(v + 2 * static_cast<std::ptrdiff_t>(i)); }
inline void set_pair(double* v, std::int32_t i, const Pair& p) { Eigen::Map<Pair>(v + 2 * static_cast<std::ptrdiff_t>(i)) = p; }

//! A level's sweep layout as plain pointers, copied into the functions that use it: the pair
//! stores may alias anything (Eigen's packet stores), which would have the compiler reload every
//! member of the level after each store.
struct Rows {
  std::int32_t n, half;
  const int* outer;
  const int* split;
  const std::int32_t* inner;
  const double* value;
  const double* diagonal;
  const double* inv;
  const char* coupled;
  explicit Rows(const Level& l)
      : n(l.n), half(l.half), outer(l.outer.data()), split(l.split.data()), inner(l.inner.data()), value(l.value.data()),
        diagonal(l.diagonal.data()), inv(l.inv_diagonal.data()), coupled(l.coupled.data()) {}
  //! s minus the entries [begin, end) times z.
  Pair minus(int begin, int end, const double* z, Pair s) const {
    for (int e = begin; e < end; ++e) s -= value[e] * pair_at(z, inner[e]);
    return s;
  }
  //! s plus the entries [begin, end) times z.
  Pair plus(int begin, int end, const double* z, Pair s) const {
    for (int e = begin; e < end; ++e) s += value[e] * pair_at(z, inner[e]);
    return s;
  }
};

//! y = b - A x.
void residual(const Level& l, const double* b, const double* x, double* y) {
  const Rows a(l);
  for (std::int32_t i = 0; i < a.n; ++i) set_pair(y, i, a.minus(a.outer[i], a.outer[i + 1], x, pair_at(b, i) - a.diagonal[i] * pair_at(x, i)));
}

//! y = A x.
void multiply(const Level& l, const double* x, double* y) {
  const Rows a(l);
  for (std::int32_t i = 0; i < a.n; ++i) set_pair(y, i, a.plus(a.outer[i], a.outer[i + 1], x, a.diagonal[i] * pair_at(x, i)));
}

//! The forward sweep (the sweep order) on A z = r from z = 0 (z need not be cleared): only the
//! entries before each row meet non-zero values; the same result as a full sweep on a zero z.
void gauss_seidel_from_zero(const Level& l, const double* r, double* z) {
  const Rows a(l);
  for (std::int32_t k = 0; k < a.half; ++k) {
    const std::int32_t i = k, j = a.half + k;
    if (j < a.n && !a.coupled[k]) {
      const Pair s = a.minus(a.outer[i], a.split[i], z, pair_at(r, i));
      const Pair t = a.minus(a.outer[j], a.split[j], z, pair_at(r, j));
      set_pair(z, i, s * a.inv[i]);
      set_pair(z, j, t * a.inv[j]);
      continue;
    }
    set_pair(z, i, a.minus(a.outer[i], a.split[i], z, pair_at(r, i)) * a.inv[i]);
    if (j < a.n) set_pair(z, j, a.minus(a.outer[j], a.split[j], z, pair_at(r, j)) * a.inv[j]);
  }
}

//! One backward sweep (the reverse of the sweep order) on A z = r. With `product`, also A z of the
//! swept z: row i's r_i minus its terms before it in the order (still the old z) is kept during the
//! sweep, and A z is that plus the same terms with the new z, so a pass over those terms instead of
//! a product with A (the BiCGSTAB iteration's products, to rounding).
void gauss_seidel_backward(const Level& l, const double* r, double* z, double* product) {
  const Rows a(l);
  auto row = [&](std::int32_t i) {
    const Pair kept = a.minus(a.outer[i], a.split[i], z, pair_at(r, i));
    if (product) set_pair(product, i, kept);
    set_pair(z, i, a.minus(a.split[i], a.outer[i + 1], z, kept) * a.inv[i]);
  };
  for (std::int32_t k = a.half; k-- > 0;) {
    const std::int32_t i = k, j = a.half + k;
    if (j < a.n && !a.coupled[k]) {
      const Pair kj = a.minus(a.outer[j], a.split[j], z, pair_at(r, j));
      const Pair ki = a.minus(a.outer[i], a.split[i], z, pair_at(r, i));
      if (product) set_pair(product, j, kj), set_pair(product, i, ki);
      const Pair t = a.minus(a.split[j], a.outer[j + 1], z, kj);
      const Pair s = a.minus(a.split[i], a.outer[i + 1], z, ki);
      set_pair(z, j, t * a.inv[j]);
      set_pair(z, i, s * a.inv[i]);
      continue;
    }
    if (j < a.n) row(j);
    row(i);
  }
  if (!product) return;
  for (std::int32_t i = 0; i < a.n; ++i) set_pair(product, i, a.plus(a.outer[i], a.split[i], z, pair_at(product, i)));
}

}  // namespace

struct MultilevelSolver::Hierarchy {
  std::deque<Level> levels;  //!< a deque: Eigen 3.4's sparse matrices copy where a vector would move them
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> coarsest;
  bool ok = true;

  //! z = A^-1 r at the coarsest level, both columns.
  void solve_coarsest(const double* r, double* z) const {
    const auto n = static_cast<Eigen::Index>(levels.back().n);
    using Pairs = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
    const Eigen::MatrixX2d rhs = Eigen::Map<const Pairs>(r, n, 2);
    const Eigen::MatrixX2d solution = coarsest.solve(rhs);
    Eigen::Map<Pairs>(z, n, 2) = solution;
  }

  //! Doubles of a cycle's scratch: level_scratch of every level but the coarsest.
  std::size_t cycle_scratch() const {
    std::size_t total = 0;
    for (std::size_t l = 0; l + 1 < levels.size(); ++l) total += level_scratch(l);
    return total;
  }
  //! A cycle's doubles at level l: the coarse right-hand side and correction and the second
  //! visit's (two columns each). The level's own residual is in a vector of the caller's.
  std::size_t level_scratch(std::size_t l) const { return 8 * static_cast<std::size_t>(levels[l].n_coarse); }

  //! z = W-cycle approximation of A_l^{-1} r (both columns), using `work` (cycle_scratch() doubles
  //! from level l on): the next level is visited twice unless it is the coarsest (solved exactly),
  //! which saves BiCGSTAB more iterations (8 to 6 on a 141 x 141 grid) than it costs. With `product`, also A_l z there. `res` is a vector of the level's size whose
  //! content is dead until the cycle ends, for the residual restricted to the next level: `product`
  //! itself (the backward sweep writes it only after the restriction), or any free one; the next
  //! level's visits take the second visit's right-hand side (not yet computed) and then the first
  //! visit's (no longer needed).
  void cycle(std::size_t l, const double* r, double* z, double* work, double* product, double* res) const {
    const Level& lv = levels[l];
    if (l + 1 == levels.size()) {
      solve_coarsest(r, z);
      if (product) multiply(lv, z, product);
      return;
    }
    gauss_seidel_from_zero(lv, r, z);
    // Coarse right-hand side P^T (r - A z). After the sweep from zero, row i's entries before it
    // and the diagonal cancel r_i (to rounding), so the residual is minus the entries after it
    // times z: half the row. Then gathered by P^T's rows.
    const auto nc = static_cast<std::size_t>(lv.n_coarse);
    double* rc = work;
    double* zc = rc + 2 * nc;
    double* rc2 = zc + 2 * nc;
    double* zc2 = rc2 + 2 * nc;
    {
      const Rows a(lv);
      for (std::int32_t i = 0; i < a.n; ++i) set_pair(res, i, a.minus(a.split[i], a.outer[i + 1], z, Pair::Zero()));
    }
    restrict_to(lv, res, rc);
    double* next = work + level_scratch(l);
    cycle(l + 1, rc, zc, next, nullptr, rc2);
    if (l + 2 < levels.size()) {
      residual(levels[l + 1], rc, zc, rc2);
      cycle(l + 1, rc2, zc2, next, nullptr, rc);
      for (std::size_t k = 0; k < 2 * nc; ++k) zc[k] += zc2[k];
    }
    prolong_add(lv, zc, z);
    gauss_seidel_backward(lv, r, z, product);
  }

  //! rc = P^T f at level l.
  static void restrict_to(const Level& lv, const double* f, double* rc) {
    const std::int32_t* outer = lv.restriction.outer.data();
    const std::int32_t* inner = lv.restriction.inner.data();
    const double* value = lv.restriction.value.data();
    const std::int32_t nc = lv.n_coarse;
    for (std::int32_t k = 0; k < nc; ++k) {
      Pair s = Pair::Zero();
      for (std::int32_t e = outer[k]; e < outer[k + 1]; ++e) s += value[e] * pair_at(f, inner[e]);
      set_pair(rc, k, s);
    }
  }

  //! z += P zc at level l.
  static void prolong_add(const Level& lv, const double* zc, double* z) {
    const int* p_outer = lv.prolong.outerIndexPtr();
    const int* p_inner = lv.prolong.innerIndexPtr();
    const double* p_value = lv.prolong.valuePtr();
    const std::int32_t n = lv.n;
    for (std::int32_t i = 0; i < n; ++i) {
      Pair s = pair_at(z, i);
      for (int e = p_outer[i]; e < p_outer[i + 1]; ++e) s += p_value[e] * pair_at(zc, p_inner[e]);
      set_pair(z, i, s);
    }
  }

  //! Doubles of nested_start's scratch: per level below the finest, its right-hand side, start,
  //! residual, correction and the cycle's residual, two columns each.
  std::size_t nested_scratch() const {
    std::size_t total = 0;
    for (std::size_t l = 1; l < levels.size(); ++l) total += 10 * static_cast<std::size_t>(levels[l].n);
    return total;
  }

  //! x = the nested-iteration (full multigrid) approximation of A^-1 b: b restricted to every
  //! level by P^T, the coarsest level solved exactly, and each finer level started from the
  //! prolonged solution of the next and corrected by one cycle. r, z and `res` (the cycle's) are
  //! finest-level scratch, `work` the cycle's, `nested` nested_scratch() doubles.
  void nested_start(const double* b, double* x, double* r, double* z, double* res, double* work, double* nested) const {
    const std::size_t n_levels = levels.size();
    std::vector<const double*> bl(n_levels);
    std::vector<double*> xl(n_levels), rl(n_levels), zl(n_levels), sl(n_levels), wl(n_levels);
    bl[0] = b, xl[0] = x, rl[0] = r, zl[0] = z, sl[0] = res, wl[0] = work;
    for (std::size_t l = 1; l < n_levels; ++l) {
      const auto n = 2 * static_cast<std::size_t>(levels[l].n);
      double* restricted = nested;
      bl[l] = restricted, xl[l] = nested + n, rl[l] = nested + 2 * n, zl[l] = nested + 3 * n, sl[l] = nested + 4 * n;
      nested += 5 * n;
      wl[l] = wl[l - 1] + level_scratch(l - 1);
      restrict_to(levels[l - 1], bl[l - 1], restricted);  // b_l = P^T b_{l-1}
    }
    solve_coarsest(bl[n_levels - 1], xl[n_levels - 1]);
    for (std::size_t l = n_levels - 1; l-- > 0;) {
      const Level& lv = levels[l];
      std::fill_n(xl[l], 2 * static_cast<std::size_t>(lv.n), 0.0);
      prolong_add(lv, xl[l + 1], xl[l]);
      residual(lv, bl[l], xl[l], rl[l]);
      cycle(l, rl[l], zl[l], wl[l], nullptr, sl[l]);
      for (std::size_t k = 0; k < 2 * static_cast<std::size_t>(lv.n); ++k) xl[l][k] += zl[l][k];
    }
  }

  //! BiCGSTAB (right-preconditioned by the cycle) on A x = b for both columns at once (each with
  //! its own scalars), from the given x (from nested_start's when `nested`), until |b - A x| <=
  //! goal in each; b and x hold the columns side by side. Returns each column's iterations. A
  //! column that is done (or breaks down) keeps its x: its lanes of r and the search vectors are
  //! zeroed and its step lengths are 0, so that the other column's passes leave it exactly as it
  //! is.
  //! `residual_norm` is each column's |b - A x| of the x returned.
  std::array<int, 2> solve_both(const double* b, double* x, std::array<double, 2> goal, int max_iterations, bool nested,
                                std::array<double, 2>& residual_norm) const;
};

std::array<int, 2> MultilevelSolver::Hierarchy::solve_both(const double* b, double* x, std::array<double, 2> goal, int max_iterations,
                                                           bool nested, std::array<double, 2>& residual_norm) const {
  const std::int32_t n = levels.front().n;
  const std::size_t n2 = 2 * static_cast<std::size_t>(n);
  // Scratch: x (from a given start; from the nested one the iteration runs in the caller's x), r (s
  // in place), r0, p, v, y (z in place), t, then the cycle's.
  std::vector<double> memory((nested ? 6 : 7) * n2 + cycle_scratch() + (nested ? nested_scratch() : 0));
  double* xb = nested ? x : memory.data();
  double* r = nested ? memory.data() : xb + n2;
  double* r0 = r + n2;
  double* p = r0 + n2;
  double* v = p + n2;
  double* y = v + n2;
  double* t = y + n2;
  double* work = t + n2;
  if (nested) nested_start(b, xb, r0, y, t, work, work + cycle_scratch());
  else std::copy_n(x, n2, xb);
  residual(levels.front(), b, xb, r);
  std::copy_n(r, n2, r0);
  std::fill_n(p, n2, 0.0);
  std::fill_n(v, n2, 0.0);
  // Per column: the sums of the two lanes of a dot product.
  auto dot = [&](const double* u, const double* w) {
    Pair s = Pair::Zero();
    for (std::int32_t i = 0; i < n; ++i) s += pair_at(u, i) * pair_at(w, i);
    return s;
  };
  std::array<bool, 2> live{};
  std::array<int, 2> iterations{1, 1};
  // A column done: its lanes of the iteration's vectors are zeroed (x is kept).
  auto finish = [&](int c, int count) {
    live[static_cast<std::size_t>(c)] = false;
    iterations[static_cast<std::size_t>(c)] = count;
    for (double* u : {r, p, v, t})
      for (std::size_t i = static_cast<std::size_t>(c); i < n2; i += 2) u[i] = 0.0;
  };
  {
    const Pair rr = dot(r, r);
    for (int c = 0; c < 2; ++c) {
      live[static_cast<std::size_t>(c)] = true;
      if (!(std::sqrt(rr[c]) > goal[static_cast<std::size_t>(c)])) finish(c, 1);
    }
  }
  Pair rho = Pair::Ones(), alpha = Pair::Ones(), omega = Pair::Ones();
  for (int it = 0; it < max_iterations && (live[0] || live[1]); ++it) {
    const Pair rho_next = dot(r0, r);
    Pair beta = Pair::Zero();
    for (int c = 0; c < 2; ++c) {
      if (!live[static_cast<std::size_t>(c)]) continue;
      if (rho_next[c] == 0 || omega[c] == 0) {
        finish(c, it + 1);
        continue;
      }
      beta[c] = (rho_next[c] / rho[c]) * (alpha[c] / omega[c]);
      rho[c] = rho_next[c];
    }
    if (!live[0] && !live[1]) break;
    for (std::int32_t i = 0; i < n; ++i) set_pair(p, i, pair_at(r, i) + beta * (pair_at(p, i) - omega * pair_at(v, i)));
    cycle(0, p, y, work, v, v);  // and v = A y
    const Pair r0v = dot(r0, v);
    Pair step = Pair::Zero();
    for (int c = 0; c < 2; ++c) {
      if (!live[static_cast<std::size_t>(c)]) continue;
      if (r0v[c] == 0) {
        finish(c, it + 1);
        continue;
      }
      alpha[c] = rho[c] / r0v[c];
      step[c] = alpha[c];
    }
    // s = r - alpha v, kept in r.
    for (std::int32_t i = 0; i < n; ++i) {
      set_pair(r, i, pair_at(r, i) - step * pair_at(v, i));
      set_pair(xb, i, pair_at(xb, i) + step * pair_at(y, i));
    }
    {
      const Pair ss = dot(r, r);
      for (int c = 0; c < 2; ++c)
        if (live[static_cast<std::size_t>(c)] && std::sqrt(ss[c]) <= goal[static_cast<std::size_t>(c)]) finish(c, it + 1);
    }
    if (!live[0] && !live[1]) break;
    cycle(0, r, y, work, t, t);  // z = M s, kept in y, and t = A z
    const Pair tt = dot(t, t), tr = dot(t, r);
    step = Pair::Zero();
    for (int c = 0; c < 2; ++c) {
      if (!live[static_cast<std::size_t>(c)]) continue;
      omega[c] = tt[c] > 0 ? tr[c] / tt[c] : 0.0;
      step[c] = omega[c];
    }
    for (std::int32_t i = 0; i < n; ++i) {
      set_pair(xb, i, pair_at(xb, i) + step * pair_at(y, i));
      set_pair(r, i, pair_at(r, i) - step * pair_at(t, i));
    }
    const Pair rr = dot(r, r);
    for (int c = 0; c < 2; ++c)
      if (live[static_cast<std::size_t>(c)] && !(std::sqrt(rr[c]) > goal[static_cast<std::size_t>(c)])) finish(c, it + 2);
  }
  for (int c = 0; c < 2; ++c)
    if (live[static_cast<std::size_t>(c)]) iterations[static_cast<std::size_t>(c)] = max_iterations + 1;
  // Each column's last finite iterate (or its start), unless the iteration ran in x.
  for (std::size_t c = 0; c < 2 && xb != x; ++c) {
    bool finite = true;
    for (std::size_t i = c; i < n2; i += 2) finite = finite && std::isfinite(xb[i]);
    if (finite)
      for (std::size_t i = c; i < n2; i += 2) x[i] = xb[i];
  }
  // The returned x's residual, for the caller's check (t is free now).
  residual(levels.front(), b, x, t);
  const Pair tt = dot(t, t);
  residual_norm = {std::sqrt(tt[0]), std::sqrt(tt[1])};
  return iterations;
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
    if (!build_sweep_layout(l)) h_->ok = false;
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
    l.restriction = transpose_of(l.prolong);
    Matrix coarse = galerkin_product(l.a, l.prolong, l.restriction);
    a.swap(coarse);
  }
  // The coarser levels' matrices are in their sweep layouts (and the coarsest's LU) now.
  for (std::size_t k = 1; k < h_->levels.size(); ++k) Matrix().swap(h_->levels[k].a);
}

MultilevelSolver::~MultilevelSolver() = default;
MultilevelSolver::MultilevelSolver(MultilevelSolver&&) noexcept = default;
MultilevelSolver& MultilevelSolver::operator=(MultilevelSolver&&) noexcept = default;

int MultilevelSolver::levels() const { return static_cast<int>(h_->levels.size()); }
const MultilevelSolver::Matrix& MultilevelSolver::matrix() const { return h_->levels.front().a; }

bool MultilevelSolver::solve(const Eigen::MatrixX2d& b, Eigen::MatrixX2d& x, double tolerance, Start start) const {
  const Block bb = b;
  Block xs = x;  // sized and cleared by the solve when its rows are not b's
  const bool ok = solve(bb, xs, tolerance, start);
  x = xs;
  return ok;
}

bool MultilevelSolver::solve(const Block& b, Block& x, double tolerance, Start start) const {
  const bool nested = start == Start::nested;
  iterations_ = 0;
  if (x.rows() != b.rows()) x = Block::Zero(b.rows(), 2);
  if (!h_->ok) return false;
  // The two columns side by side, one solve on this thread (the same arithmetic on any thread count).
  const std::array<double, 2> goal{tolerance * b.col(0).norm(), tolerance * b.col(1).norm()};
  std::array<double, 2> residual_norm{};
  const std::array<int, 2> iterations = h_->solve_both(b.data(), x.data(), goal, options_.max_iterations, nested, residual_norm);
  iterations_ = std::max(iterations[0], iterations[1]);
  // solve_both leaves x as `solve` says, and measures the residual of what it leaves.
  for (int c = 0; c < 2; ++c)
    if (!(residual_norm[static_cast<std::size_t>(c)] <= goal[static_cast<std::size_t>(c)] * 1.0001 + 1e-300)) return false;
  return true;
}

}  // namespace meshfit
