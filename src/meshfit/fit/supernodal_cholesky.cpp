#include "meshfit/fit/supernodal_cholesky.h"

#include <algorithm>
#include <limits>

#include <Eigen/OrderingMethods>

#include "meshfit/core/assert.h"

namespace meshfit {
namespace {

constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstBlock = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

}  // namespace

void SupernodalCholesky::analyze_pattern(const Matrix& a) {
  MESHFIT_ENSURE(a.rows() == a.cols() && a.isCompressed(), "supernodal Cholesky: a square compressed matrix");
  const int n = static_cast<int>(a.rows());
  // The ordering Eigen's SimplicialLLT uses: AMD on the full symmetric pattern.
  perm_.assign(static_cast<std::size_t>(n), 0);
  if (n > 0) {
    Matrix full;
    full = a.selfadjointView<Eigen::Lower>();
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;  // order.indices()[new] = old
    Eigen::AMDOrdering<int>()(full, order);
    for (int k = 0; k < n; ++k) perm_[static_cast<std::size_t>(order.indices()[k])] = k;
  }
  // Below-diagonal rows of each permuted column of A.
  std::vector<std::vector<int>> below(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j)
    for (Matrix::InnerIterator it(a, j); it; ++it) {
      if (it.row() <= j) continue;
      const int r = perm_[static_cast<std::size_t>(it.row())], c = perm_[static_cast<std::size_t>(j)];
      below[static_cast<std::size_t>(std::min(r, c))].push_back(std::max(r, c));
    }
  // Column structures of L (rows below the diagonal): a column's own rows and its children's
  // rows other than itself; its parent in the elimination tree is its first row.
  std::vector<std::vector<int>> structure(static_cast<std::size_t>(n));
  std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
  std::vector<int> parent(static_cast<std::size_t>(n), -1), mark(static_cast<std::size_t>(n), -1);
  for (int j = 0; j < n; ++j) {
    auto& s = structure[static_cast<std::size_t>(j)];
    mark[static_cast<std::size_t>(j)] = j;
    auto add = [&](int r) {
      if (mark[static_cast<std::size_t>(r)] != j) {
        mark[static_cast<std::size_t>(r)] = j;
        s.push_back(r);
      }
    };
    for (const int r : below[static_cast<std::size_t>(j)]) add(r);
    for (const int c : children[static_cast<std::size_t>(j)])
      for (const int r : structure[static_cast<std::size_t>(c)]) add(r);
    std::sort(s.begin(), s.end());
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
  for (int j = 0; j < n; ++j)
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
  values_.clear();
  analyzed_ = true;
  factorized_ = false;
}

bool SupernodalCholesky::factorize(const Matrix& a) {
  MESHFIT_ENSURE(analyzed_ && static_cast<std::size_t>(a.nonZeros()) == dest_.size() && static_cast<std::size_t>(a.rows()) == n(),
                 "supernodal Cholesky: factorize needs the analyzed pattern");
  factorized_ = false;
  values_.assign(value_begin_.back(), 0.0);
  for (std::size_t k = 0; k < dest_.size(); ++k)
    if (dest_[k] != npos) values_[dest_[k]] = a.valuePtr()[k];
  std::vector<int> position(n(), 0);
  Eigen::MatrixXd product;
  const std::size_t n_snodes = supernodes();
  for (std::size_t t = 0; t < n_snodes; ++t) {
    const int width = first_[t + 1] - first_[t];
    const int height = row_begin_[t + 1] - row_begin_[t];
    const int* t_rows = rows_.data() + row_begin_[t];
    for (int i = 0; i < height; ++i) position[static_cast<std::size_t>(t_rows[i])] = i;
    Block block(values_.data() + value_begin_[t], height, width, Eigen::OuterStride<>(height));
    for (int u = update_begin_[t]; u < update_begin_[t + 1]; ++u) {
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
  }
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
