#include "meshfit/fit/supernodal_cholesky.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <memory>
#include <span>

#include <Eigen/OrderingMethods>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for_each.h>
#include <tbb/task_arena.h>

#include "meshfit/core/assert.h"
#include "meshfit/core/cancel.h"

namespace meshfit {
namespace {

constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstBlock = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

//! The full symmetric pattern of the lower triangle of `a` (values 1), rows sorted.
SupernodalCholesky::Matrix symmetric_pattern(const SupernodalCholesky::Matrix& a) {
  const int n = static_cast<int>(a.cols());
  std::vector<int> count(static_cast<std::size_t>(n) + 1, 0);
  for (int j = 0; j < n; ++j)
    for (Eigen::Index k = a.outerIndexPtr()[j]; k < a.outerIndexPtr()[j + 1]; ++k) {
      const int i = a.innerIndexPtr()[k];
      if (i < j) continue;
      ++count[static_cast<std::size_t>(j) + 1];
      if (i != j) ++count[static_cast<std::size_t>(i) + 1];
    }
  for (int j = 0; j < n; ++j) count[static_cast<std::size_t>(j) + 1] += count[static_cast<std::size_t>(j)];
  SupernodalCholesky::Matrix full(n, n);
  full.resizeNonZeros(count.back());
  std::copy(count.begin(), count.end(), full.outerIndexPtr());
  // Column c gets its mirrored entries (rows < c) while the earlier columns are visited, then its
  // own: ascending either way.
  for (int j = 0; j < n; ++j)
    for (Eigen::Index k = a.outerIndexPtr()[j]; k < a.outerIndexPtr()[j + 1]; ++k) {
      const int i = a.innerIndexPtr()[k];
      if (i < j) continue;
      full.innerIndexPtr()[count[static_cast<std::size_t>(j)]++] = i;
      if (i != j) full.innerIndexPtr()[count[static_cast<std::size_t>(i)]++] = j;
    }
  std::fill(full.valuePtr(), full.valuePtr() + full.nonZeros(), 1.0);
  return full;
}

//! Group of each column of the symmetric pattern `full` (diagonal stored): columns with equal
//! patterns share one, numbered in order of their first column.
std::vector<int> indistinguishable_groups(const SupernodalCholesky::Matrix& full) {
  const int n = static_cast<int>(full.cols());
  auto rows = [&](int j) { return std::span<const int>(full.innerIndexPtr() + full.outerIndexPtr()[j], full.innerIndexPtr() + full.outerIndexPtr()[j + 1]); };
  std::vector<std::pair<std::uint64_t, int>> keyed(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    std::uint64_t h = 1469598103934665603ull;
    for (const int r : rows(j)) h = (h ^ static_cast<std::uint64_t>(r)) * 1099511628211ull;
    keyed[static_cast<std::size_t>(j)] = {h, j};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> group(static_cast<std::size_t>(n), -1), leader(static_cast<std::size_t>(n), -1);
  for (std::size_t b = 0; b < keyed.size();) {
    std::size_t e = b;
    while (e < keyed.size() && keyed[e].first == keyed[b].first) ++e;
    // Within one hash, each column joins the first earlier one with the same rows.
    for (std::size_t i = b; i < e; ++i) {
      const int j = keyed[i].second;
      leader[static_cast<std::size_t>(j)] = j;
      for (std::size_t k = b; k < i; ++k) {
        const int c = keyed[k].second;
        if (leader[static_cast<std::size_t>(c)] == c && std::ranges::equal(rows(c), rows(j))) {
          leader[static_cast<std::size_t>(j)] = c;
          break;
        }
      }
    }
    b = e;
  }
  int n_groups = 0;
  for (int j = 0; j < n; ++j) {
    const int l = leader[static_cast<std::size_t>(j)];
    group[static_cast<std::size_t>(j)] = l == j ? n_groups++ : group[static_cast<std::size_t>(l)];
  }
  return group;
}

}  // namespace

void SupernodalCholesky::analyze_pattern(const Matrix& a) {
  MESHFIT_ENSURE(a.rows() == a.cols() && a.isCompressed(), "supernodal Cholesky: a square compressed matrix");
  const int n = static_cast<int>(a.rows());
  analyzed_ = factorized_ = false;  // until the analysis is complete (it may be cancelled)
  // AMD (Eigen's, as SimplicialLLT's) on the quotient graph of indistinguishable columns (equal
  // patterns with the diagonal: a curve's interior unknowns), each group's columns kept together
  // in ascending order: much cheaper than AMD on all columns, and such groups become supernodes.
  perm_.assign(static_cast<std::size_t>(n), 0);
  if (n > 0) {
    const Matrix full = symmetric_pattern(a);
    throw_if_cancelled(cancel_);
    const std::vector<int> group = indistinguishable_groups(full);
    throw_if_cancelled(cancel_);
    const int n_groups = group.empty() ? 0 : *std::max_element(group.begin(), group.end()) + 1;
    std::vector<int> representative(static_cast<std::size_t>(n_groups), -1);
    for (int j = 0; j < n; ++j)
      if (representative[static_cast<std::size_t>(group[static_cast<std::size_t>(j)])] < 0) representative[static_cast<std::size_t>(group[static_cast<std::size_t>(j)])] = j;
    // The quotient graph's pattern, sorted rows.
    std::vector<int> outer(1, 0), inner, seen(static_cast<std::size_t>(n_groups), -1);
    for (int g = 0; g < n_groups; ++g) {
      if (g % 1024 == 0) throw_if_cancelled(cancel_);
      const std::size_t begin = inner.size();
      for (Matrix::InnerIterator it(full, representative[static_cast<std::size_t>(g)]); it; ++it) {
        const int h = group[static_cast<std::size_t>(it.row())];
        if (seen[static_cast<std::size_t>(h)] != g) {
          seen[static_cast<std::size_t>(h)] = g;
          inner.push_back(h);
        }
      }
      std::sort(inner.begin() + static_cast<std::ptrdiff_t>(begin), inner.end());
      outer.push_back(static_cast<int>(inner.size()));
    }
    Matrix quotient(n_groups, n_groups);
    quotient.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
    std::copy(outer.begin(), outer.end(), quotient.outerIndexPtr());
    std::copy(inner.begin(), inner.end(), quotient.innerIndexPtr());
    std::fill(quotient.valuePtr(), quotient.valuePtr() + inner.size(), 1.0);
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;  // order.indices()[new] = old
    Eigen::AMDOrdering<int>()(quotient, order);
    throw_if_cancelled(cancel_);
    std::vector<int> group_start(static_cast<std::size_t>(n_groups) + 1, 0);
    for (int j = 0; j < n; ++j) ++group_start[static_cast<std::size_t>(group[static_cast<std::size_t>(j)]) + 1];
    std::vector<int> at(static_cast<std::size_t>(n_groups), 0);  // first new index of each group
    for (int k = 0, next = 0; k < n_groups; ++k) {
      const int g = order.indices()[k];
      at[static_cast<std::size_t>(g)] = next;
      next += group_start[static_cast<std::size_t>(g) + 1];
    }
    for (int j = 0; j < n; ++j) perm_[static_cast<std::size_t>(j)] = at[static_cast<std::size_t>(group[static_cast<std::size_t>(j)])]++;
  }
  // Below-diagonal rows of each permuted column of A.
  std::vector<std::vector<int>> below(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    if (j % 4096 == 0) throw_if_cancelled(cancel_);
    for (Matrix::InnerIterator it(a, j); it; ++it) {
      if (it.row() <= j) continue;
      const int r = perm_[static_cast<std::size_t>(it.row())], c = perm_[static_cast<std::size_t>(j)];
      below[static_cast<std::size_t>(std::min(r, c))].push_back(std::max(r, c));
    }
  }
  // Column structures of L (rows below the diagonal): a column's own rows and its children's
  // rows other than itself; its parent in the elimination tree is its first row.
  std::vector<std::vector<int>> structure(static_cast<std::size_t>(n));
  std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
  std::vector<int> parent(static_cast<std::size_t>(n), -1), mark(static_cast<std::size_t>(n), -1);
  for (int j = 0; j < n; ++j) {
    if (j % 256 == 0) throw_if_cancelled(cancel_);  // the symbolic factorization: O(entries of L)
    auto& s = structure[static_cast<std::size_t>(j)];
    mark[static_cast<std::size_t>(j)] = j;
    auto add = [&](int r) {
      if (mark[static_cast<std::size_t>(r)] != j) {
        mark[static_cast<std::size_t>(r)] = j;
        s.push_back(r);
      }
    };
    for (const int c : children[static_cast<std::size_t>(j)])
      for (const int r : structure[static_cast<std::size_t>(c)]) add(r);
    for (const int r : below[static_cast<std::size_t>(j)]) add(r);
    if (!std::is_sorted(s.begin(), s.end())) std::sort(s.begin(), s.end());
    if (!s.empty()) {
      parent[static_cast<std::size_t>(j)] = s.front();
      children[static_cast<std::size_t>(s.front())].push_back(j);
    }
  }
  // Fundamental supernodes: j joins j - 1's when it is j - 1's parent, its only child, and
  // j - 1's structure is j's plus j itself.
  first_.clear();
  for (int j = 0; j < n; ++j) {
    const bool joins = j > 0 && parent[static_cast<std::size_t>(j - 1)] == j && children[static_cast<std::size_t>(j)].size() == 1 &&
                       structure[static_cast<std::size_t>(j - 1)].size() == structure[static_cast<std::size_t>(j)].size() + 1;
    if (!joins) first_.push_back(j);
  }
  first_.push_back(n);
  const std::size_t n_snodes = first_.size() - 1;
  snode_.assign(static_cast<std::size_t>(n), 0);
  row_begin_.assign(1, 0);
  rows_.clear();
  value_begin_.assign(1, 0);
  for (std::size_t s = 0; s < n_snodes; ++s) {
    if (s % 256 == 0) throw_if_cancelled(cancel_);
    const int f = first_[s], l = first_[s + 1];
    for (int c = f; c < l; ++c) {
      snode_[static_cast<std::size_t>(c)] = static_cast<int>(s);
      rows_.push_back(c);
    }
    const auto& rest = structure[static_cast<std::size_t>(l - 1)];
    rows_.insert(rows_.end(), rest.begin(), rest.end());
    row_begin_.push_back(static_cast<int>(rows_.size()));
    const auto height = static_cast<std::size_t>(row_begin_[s + 1] - row_begin_[s]);
    value_begin_.push_back(value_begin_.back() + height * static_cast<std::size_t>(l - f));
  }
  // Where each stored lower entry of A goes.
  dest_.assign(static_cast<std::size_t>(a.nonZeros()), npos);
  for (int j = 0; j < n; ++j) {
    if (j % 4096 == 0) throw_if_cancelled(cancel_);
    for (Eigen::Index k = a.outerIndexPtr()[j]; k < a.outerIndexPtr()[j + 1]; ++k) {
      const int i = a.innerIndexPtr()[k];
      if (i < j) continue;
      const int r = std::max(perm_[static_cast<std::size_t>(i)], perm_[static_cast<std::size_t>(j)]);
      const int c = std::min(perm_[static_cast<std::size_t>(i)], perm_[static_cast<std::size_t>(j)]);
      const auto s = static_cast<std::size_t>(snode_[static_cast<std::size_t>(c)]);
      const int* begin = rows_.data() + row_begin_[s];
      const int* end = rows_.data() + row_begin_[s + 1];
      const int* at = std::lower_bound(begin, end, r);
      MESHFIT_ENSURE(at != end && *at == r, "supernodal Cholesky: an entry outside the factor's structure");
      dest_[static_cast<std::size_t>(k)] = value_begin_[s] + static_cast<std::size_t>(c - first_[s]) * static_cast<std::size_t>(end - begin) +
                                           static_cast<std::size_t>(at - begin);
    }
  }
  // Updates: each supernode's rows below its block, grouped by the supernode they are columns of.
  std::vector<std::vector<Update>> into(n_snodes);
  for (std::size_t s = 0; s < n_snodes; ++s) {
    const int width = first_[s + 1] - first_[s];
    const int* r = rows_.data() + row_begin_[s] + width;
    const int m = row_begin_[s + 1] - row_begin_[s] - width;
    for (int q0 = 0; q0 < m;) {
      const int t = snode_[static_cast<std::size_t>(r[q0])];
      int q1 = q0 + 1;
      while (q1 < m && snode_[static_cast<std::size_t>(r[q1])] == t) ++q1;
      into[static_cast<std::size_t>(t)].push_back({static_cast<int>(s), q0, q1});
      q0 = q1;
    }
  }
  update_begin_.assign(1, 0);
  updates_.clear();
  for (const auto& list : into) {
    updates_.insert(updates_.end(), list.begin(), list.end());
    update_begin_.push_back(static_cast<int>(updates_.size()));
  }
  // The elimination tree of the supernodes: a supernode's parent holds its first row below it.
  parent_.assign(n_snodes, -1);
  children_.assign(n_snodes, 0);
  for (std::size_t s = 0; s < n_snodes; ++s) {
    const int width = first_[s + 1] - first_[s];
    if (row_begin_[s + 1] - row_begin_[s] == width) continue;
    const int p = snode_[static_cast<std::size_t>(rows_[static_cast<std::size_t>(row_begin_[s] + width)])];
    parent_[s] = p;
    ++children_[static_cast<std::size_t>(p)];
  }
  values_.clear();
  analyzed_ = true;
  factorized_ = false;
}

bool SupernodalCholesky::factor_supernode(std::size_t t, std::vector<int>& position, Eigen::MatrixXd& product) {
  const int width = first_[t + 1] - first_[t];
  const int height = row_begin_[t + 1] - row_begin_[t];
  const int* t_rows = rows_.data() + row_begin_[t];
  for (int i = 0; i < height; ++i) position[static_cast<std::size_t>(t_rows[i])] = i;
  Block block(values_.data() + value_begin_[t], height, width, Eigen::OuterStride<>(height));
  for (int u = update_begin_[t]; u < update_begin_[t + 1]; ++u) {
    if (cancel_requested(cancel_)) return false;  // a large supernode gathers many updates
    const Update& up = updates_[static_cast<std::size_t>(u)];
    const auto s = static_cast<std::size_t>(up.source);
    const int s_width = first_[s + 1] - first_[s];
    const int s_height = row_begin_[s + 1] - row_begin_[s];
    const int m = s_height - s_width;
    const int* s_rows = rows_.data() + row_begin_[s] + s_width;
    const ConstBlock b(values_.data() + value_begin_[s] + s_width, m, s_width, Eigen::OuterStride<>(s_height));
    const int k = m - up.q0, c = up.q1 - up.q0;
    product.noalias() = b.middleRows(up.q0, k) * b.middleRows(up.q0, c).transpose();
    for (int j = 0; j < c; ++j) {
      double* column = block.data() + static_cast<Eigen::Index>(s_rows[up.q0 + j] - first_[t]) * height;
      for (int i = j; i < k; ++i) column[position[static_cast<std::size_t>(s_rows[up.q0 + i])]] -= product(i, j);
    }
  }
  auto diagonal = block.topRows(width);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>>> llt(diagonal);
  if (llt.info() != Eigen::Success) return false;
  if (height > width)
    diagonal.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(block.bottomRows(height - width));
  return true;
}

bool SupernodalCholesky::factorize(const Matrix& a) {
  MESHFIT_ENSURE(analyzed_ && static_cast<std::size_t>(a.nonZeros()) == dest_.size() && static_cast<std::size_t>(a.rows()) == n(),
                 "supernodal Cholesky: factorize needs the analyzed pattern");
  factorized_ = false;
  values_.assign(value_begin_.back(), 0.0);
  for (std::size_t k = 0; k < dest_.size(); ++k)
    if (dest_[k] != npos) values_[dest_[k]] = a.valuePtr()[k];
  const std::size_t n_snodes = supernodes();
  // Small factors in column order on this thread: a task per supernode costs more than it saves
  // there.
  constexpr std::size_t parallel_from = std::size_t{1} << 16;  // factor entries
  if (values_.size() < parallel_from) {
    std::vector<int> position(n(), 0);
    Eigen::MatrixXd product;
    for (std::size_t t = 0; t < n_snodes; ++t)
      if (cancel_requested(cancel_) || !factor_supernode(t, position, product)) return false;
    factorized_ = true;
    return true;
  }
  // Each supernode as soon as its children are done: the leaves first, then each parent when its
  // last child ends (the one that ends it adds it). The supernodes below a supernode are exactly
  // those whose updates it reads, and each writes only its own block.
  struct Scratch {
    std::vector<int> position;
    Eigen::MatrixXd product;
  };
  tbb::enumerable_thread_specific<Scratch> scratch([&] { return Scratch{std::vector<int>(n(), 0), {}}; });
  const auto waiting = std::make_unique<std::atomic<int>[]>(n_snodes);
  std::vector<int> leaves;
  for (std::size_t t = 0; t < n_snodes; ++t) {
    waiting[t].store(children_[t], std::memory_order_relaxed);
    if (children_[t] == 0) leaves.push_back(static_cast<int>(t));
  }
  std::atomic<bool> failed{false};
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for_each(leaves.begin(), leaves.end(), [&](int t, tbb::feeder<int>& feeder) {
      Scratch& own = scratch.local();
      if (cancel_requested(cancel_)) failed.store(true, std::memory_order_relaxed);
      if (!failed.load(std::memory_order_relaxed) && !factor_supernode(static_cast<std::size_t>(t), own.position, own.product))
        failed.store(true, std::memory_order_relaxed);
      const int p = parent_[static_cast<std::size_t>(t)];
      if (p >= 0 && waiting[static_cast<std::size_t>(p)].fetch_sub(1, std::memory_order_acq_rel) == 1) feeder.add(p);
    });
  });
  if (failed.load()) return false;
  factorized_ = true;
  return true;
}

Eigen::MatrixXd SupernodalCholesky::solve(const Eigen::MatrixXd& b) const {
  MESHFIT_ENSURE(factorized_ && static_cast<std::size_t>(b.rows()) == n(), "supernodal Cholesky: solve needs a factorization");
  Eigen::MatrixXd x(b.rows(), b.cols());
  for (std::size_t i = 0; i < n(); ++i) x.row(perm_[i]) = b.row(static_cast<Eigen::Index>(i));
  Eigen::MatrixXd tmp;
  const std::size_t n_snodes = supernodes();
  for (std::size_t s = 0; s < n_snodes; ++s) {  // L y = P b
    const int width = first_[s + 1] - first_[s], height = row_begin_[s + 1] - row_begin_[s], m = height - width;
    const ConstBlock block(values_.data() + value_begin_[s], height, width, Eigen::OuterStride<>(height));
    auto xs = x.middleRows(first_[s], width);
    block.topRows(width).triangularView<Eigen::Lower>().solveInPlace(xs);
    if (m == 0) continue;
    tmp.noalias() = block.bottomRows(m) * xs;
    const int* r = rows_.data() + row_begin_[s] + width;
    for (int i = 0; i < m; ++i) x.row(r[i]) -= tmp.row(i);
  }
  for (std::size_t s = n_snodes; s-- > 0;) {  // L^T z = y
    const int width = first_[s + 1] - first_[s], height = row_begin_[s + 1] - row_begin_[s], m = height - width;
    const ConstBlock block(values_.data() + value_begin_[s], height, width, Eigen::OuterStride<>(height));
    auto xs = x.middleRows(first_[s], width);
    if (m > 0) {
      const int* r = rows_.data() + row_begin_[s] + width;
      tmp.resize(m, x.cols());
      for (int i = 0; i < m; ++i) tmp.row(i) = x.row(r[i]);
      xs.noalias() -= block.bottomRows(m).transpose() * tmp;
    }
    block.topRows(width).triangularView<Eigen::Lower>().transpose().solveInPlace(xs);
  }
  Eigen::MatrixXd result(b.rows(), b.cols());
  for (std::size_t i = 0; i < n(); ++i) result.row(static_cast<Eigen::Index>(i)) = x.row(perm_[i]);
  return result;
}

std::size_t SupernodalCholesky::factor_nonzeros() const { return value_begin_.empty() ? 0 : value_begin_.back(); }

}  // namespace meshfit
