#include "meshfit/fit/multilevel_solver.h"

#include <cmath>
#include <cstdint>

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
  Matrix prolong, restrict;  //!< smoothed-aggregation prolongation P and restriction P^T
};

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

//! One Gauss-Seidel sweep on A z = r for both columns at once, forward or backward.
void gauss_seidel(const Level& l, const Block& r, Block& z, bool forward) {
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

}  // namespace

struct MultilevelSolver::Hierarchy {
  std::vector<Level> levels;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> coarsest;
  bool ok = true;

  //! Per-level buffers of a V-cycle, allocated once per solve: fresh large buffers each cycle
  //! would cost a page fault per 4 KiB every time (glibc maps them anew), more than the arithmetic.
  struct Workspace {
    std::vector<Block> residual, coarse_rhs, coarse_z;
    explicit Workspace(const std::vector<Level>& levels) {
      for (std::size_t l = 0; l + 1 < levels.size(); ++l) {
        residual.emplace_back(levels[l].a.rows(), 2);
        coarse_rhs.emplace_back(levels[l].n_coarse, 2);
        coarse_z.emplace_back(levels[l].n_coarse, 2);
      }
    }
  };

  //! z = V-cycle approximation of A_l^{-1} r. \pre z has r's size.
  void cycle(std::size_t l, const Block& r, Block& z, Workspace& ws) const {
    const Level& lv = levels[l];
    if (l + 1 == levels.size()) {
      const Eigen::MatrixX2d zc = coarsest.solve(Eigen::MatrixX2d(r));
      z = zc;
      return;
    }
    z.setZero();
    gauss_seidel(lv, r, z, true);
    Block& res = ws.residual[l];
    res = r;
    res.noalias() -= lv.a * z;
    ws.coarse_rhs[l].noalias() = lv.restrict * res;
    cycle(l + 1, ws.coarse_rhs[l], ws.coarse_z[l], ws);
    z.noalias() += lv.prolong * ws.coarse_z[l];
    gauss_seidel(lv, r, z, false);
  }
};

MultilevelSolver::MultilevelSolver(Matrix a, const MultilevelOptions& options)
    : h_(std::make_unique<Hierarchy>()), options_(options) {
  a.makeCompressed();
  for (;;) {
    Level l;
    l.a = std::move(a);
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
      h_->levels.push_back(std::move(l));
      break;
    }
    // P = (I - w D^-1 A) P0 with P0 the aggregates' indicator, w = 2/3.
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(l.a.nonZeros()));
    constexpr double w = 2.0 / 3.0;
    for (Eigen::Index i = 0; i < l.a.rows(); ++i) {
      t.emplace_back(i, agg[static_cast<std::size_t>(i)], 1.0);
      for (Matrix::InnerIterator it(l.a, i); it; ++it)
        t.emplace_back(i, agg[static_cast<std::size_t>(it.col())], -w * l.inv_diagonal[i] * it.value());
    }
    l.prolong.resize(l.a.rows(), l.n_coarse);
    l.prolong.setFromTriplets(t.begin(), t.end());
    l.restrict = l.prolong.transpose();
    const Matrix ap = l.a * l.prolong;
    a = l.restrict * ap;
    h_->levels.push_back(std::move(l));
  }
}

MultilevelSolver::~MultilevelSolver() = default;
MultilevelSolver::MultilevelSolver(MultilevelSolver&&) noexcept = default;
MultilevelSolver& MultilevelSolver::operator=(MultilevelSolver&&) noexcept = default;

int MultilevelSolver::levels() const { return static_cast<int>(h_->levels.size()); }

bool MultilevelSolver::solve(const Eigen::MatrixX2d& b, Eigen::MatrixX2d& x, double tolerance) const {
  iterations_ = 0;
  if (!h_->ok) return false;
  const Matrix& a = h_->levels.front().a;
  // Right-preconditioned BiCGSTAB on both columns at once, each with its own scalars; a column
  // that has converged (or broken down) stops moving.
  using Row = Eigen::Array<double, 1, 2>;
  auto dot = [](const Block& p, const Block& q) -> Row { return p.cwiseProduct(q).colwise().sum().array(); };
  auto norm = [](const Block& p) -> Row { return p.colwise().norm().array(); };
  Hierarchy::Workspace ws(h_->levels);
  Block xb = x;
  const Row goal = tolerance * norm(b);
  Block r = b - a * xb;
  Eigen::Array<bool, 1, 2> active = norm(r) > goal;
  const Block r0 = r;
  Block p = Block::Zero(r.rows(), 2), v = p, y = p, z = p, s = p, t = p;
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
    h_->cycle(0, p, y, ws);
    v.noalias() = a * y;
    const Row r0v = dot(r0, v);
    for (int c = 0; c < 2; ++c) {
      if (active[c] && r0v[c] == 0) active[c] = false;
      alpha[c] = active[c] ? rho[c] / r0v[c] : 0.0;
    }
    s = r - v * alpha.matrix().asDiagonal();
    xb += y * alpha.matrix().asDiagonal();
    const Eigen::Array<bool, 1, 2> s_done = norm(s) <= goal;
    for (int c = 0; c < 2; ++c)
      if (s_done[c]) active[c] = false;
    if (!active.any()) {
      r = s;
      break;
    }
    h_->cycle(0, s, z, ws);
    t.noalias() = a * z;
    const Row tt = t.colwise().squaredNorm().array(), ts = dot(t, s);
    for (int c = 0; c < 2; ++c) omega[c] = active[c] && tt[c] > 0 ? ts[c] / tt[c] : 0.0;
    xb += z * omega.matrix().asDiagonal();
    r = s - t * omega.matrix().asDiagonal();
    for (int c = 0; c < 2; ++c)
      if (s_done[c]) r.col(c) = s.col(c);
    active = active && (norm(r) > goal);
  }
  iterations_ = it + 1;
  if (!xb.allFinite()) return false;
  x = xb;
  return (norm(b - a * x) <= goal * 1.0001 + 1e-300).all();
}

}  // namespace meshfit
