#include "meshfit/fit/patch_assembly.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include <Eigen/Dense>

#include "meshfit/spline/knot_vector.h"

namespace meshfit::detail {
namespace {

//! Adds knot cells' sums to the half band `a` and right-hand side `r` of a patch (n_u x n_v control
//! points, degree p). A cell's `uv` are the m x m sums U V^T (column-major, m = (p+1)(p+2)/2, U the
//! distinct products Nu_i Nu_k for i <= k in row order, V likewise in v) and its `rhs` the sums of
//! x Nu_i Nv_j, pp x 3 column-major with row i (p + 1) + j (pp = (p+1)^2).
class BandScatter {
 public:
  BandScatter(int p, int n_v, double* a, Vec3* r) : p_(p), n_v_(n_v), a_(a), r_(r) {
    for (int i = 0, e = 0; i <= p; ++i)
      for (int k = i; k <= p; ++k) tri_[static_cast<std::size_t>(i * (p + 1) + k)] = e++;
  }
  void add(int iu, int iv, const double* uv, const double* rhs) const {
    const int p = p_, p1 = p + 1, b = 2 * p + 1, half = p1 * b, m = p1 * (p1 + 1) / 2, pp = p1 * p1;
    const int* tri = tri_.data();  // tri[i * p1 + k] (i <= k): index of Nu_i Nu_k among the m products
    for (int i = 0; i < p1; ++i)
      for (int j = 0; j < p1; ++j) {
        const std::ptrdiff_t row = (iu + i) * n_v_ + (iv + j);
        const int w = i * p1 + j;
        r_[row] += Vec3(rhs[w], rhs[pp + w], rhs[2 * pp + w]);
        double* band_row = a_ + row * half;
        // (k2, l2) after (i, j) in local order: the rest of row i, then the full rows below;
        // the product U_(i k2) V_(j l2) is uv[V index * m + U index].
        for (int k2 = i; k2 < p1; ++k2) {
          const double* u_col = uv + tri[i * p1 + k2];
          for (int l2 = k2 == i ? j : 0; l2 < p1; ++l2) band_row[(k2 - i) * b + p + l2 - j] += u_col[tri[std::min(j, l2) * p1 + std::max(j, l2)] * m];
        }
      }
  }

 private:
  int p_, n_v_;
  double* a_;
  Vec3* r_;
  std::array<int, (max_spline_degree + 1) * (max_spline_degree + 1)> tri_{};
};

//! A patch's sums per knot cell: `block` doubles for each touched cell, zeroed at its first touch,
//! kept in first-touch order until drained.
class CellSums {
 public:
  CellSums(std::size_t n_cells, std::size_t block) : block_(block), slot_of_cell_(n_cells, -1) {}
  void reserve(std::size_t n_cells) { sums_.reserve(n_cells * block_); }
  bool touched(std::size_t cell) const { return slot_of_cell_[cell] >= 0; }
  bool empty() const { return cells_.empty(); }
  std::size_t doubles() const { return sums_.size(); }
  double* at(std::size_t cell) {
    std::int32_t& slot = slot_of_cell_[cell];
    if (slot < 0) {
      slot = static_cast<std::int32_t>(cells_.size());
      cells_.push_back(cell);
      sums_.resize(sums_.size() + block_, 0.0);
    }
    return sums_.data() + static_cast<std::size_t>(slot) * block_;
  }
  //! f(cell, its sums) for every touched cell in first-touch order; then none is touched.
  template <class F>
  void drain(F&& f) {
    for (std::size_t s = 0; s < cells_.size(); ++s) {
      f(cells_[s], static_cast<const double*>(sums_.data() + s * block_));
      slot_of_cell_[cells_[s]] = -1;
    }
    cells_.clear();
    sums_.clear();
  }

 private:
  std::size_t block_;
  std::vector<std::int32_t> slot_of_cell_;
  std::vector<std::size_t> cells_;
  std::vector<double> sums_;
};

//! Local normal equations (half band, see PatchFitter::half_band) of the patch points [begin, end),
//! added to a and r; the degree fixed at compile time (Fixed > 0) or taken from the basis.
//!
//! A point in knot cell (iu, iv) with basis values Nu, Nv adds Nu_i Nv_j Nu_k Nv_l = U_ik V_jl to
//! the entry of local control points (i, j) and (k, l), U and V the m = (p+1)(p+2)/2 distinct
//! products of its u and of its v values. So the points are summed per cell as the m x m outer
//! product U V^T (100 products for a cubic, in rows the compiler vectorizes, against 136 scattered
//! band updates) and the right-hand side as (x Nu_i) Nv_j; each touched cell is added to the band
//! once at the end (or when its scratch exceeds a bound, for high degrees), in first-touch order.
template <int Fixed>
void accumulate_patch_points(const UniformBasis& basis_u, const UniformBasis& basis_v, const FitPoints& points, std::size_t begin,
                             std::size_t end, double* a, Vec3* r) {
  constexpr int max_p1 = max_spline_degree + 1, max_m = max_p1 * (max_p1 + 1) / 2;
  // Compile-time sizes for a fixed degree, else run-time sizes within the largest degree's.
  constexpr int P1 = Fixed > 0 ? Fixed + 1 : Eigen::Dynamic, M = Fixed > 0 ? (Fixed + 1) * (Fixed + 2) / 2 : Eigen::Dynamic;
  constexpr int PP = Fixed > 0 ? (Fixed + 1) * (Fixed + 1) : Eigen::Dynamic;
  constexpr int max_products = Fixed > 0 ? M : max_m, max_values = Fixed > 0 ? P1 : max_p1;
  using Products = Eigen::Matrix<double, M, 1, 0, max_products, 1>;
  using Values = Eigen::Matrix<double, P1, 1, 0, max_values, 1>;
  const int p = Fixed > 0 ? Fixed : basis_u.degree(), p1 = p + 1, spans_u = basis_u.n() - p, spans_v = basis_v.n() - p;
  const int m = p1 * (p1 + 1) / 2, pp = p1 * p1;
  // Per cell: U V^T (m x m, column-major), then the right-hand side, pp x 3 column-major (row i p1 + j).
  const std::size_t block = static_cast<std::size_t>(m * m + 3 * pp);
  CellSums sums(static_cast<std::size_t>(spans_u * spans_v), block);
  const BandScatter band(p, basis_v.n(), a, r);
  auto to_band = [&](std::size_t cell, const double* acc) {
    band.add(static_cast<int>(cell) / spans_v, static_cast<int>(cell) % spans_v, acc, acc + m * m);
  };
  constexpr std::size_t max_scratch = std::size_t{1} << 17;  // doubles (1 MiB); a cubic's 49 cells take 7,252
  // The basis values of a batch of points first (independent chains of Horner steps, which the
  // processor overlaps), then their products into the cells.
  constexpr std::size_t batch = 32;
  std::array<std::array<double, max_p1>, batch> nu, nv;
  std::array<std::int32_t, batch> cell;
  Products cu(m), cv(m);
  Values bu(p1), bv(p1);
  for (std::size_t first = begin; first < end; first += batch) {
    const std::size_t count = std::min(batch, end - first);
    for (std::size_t q = 0; q < count; ++q) {
      const Vec2& uv = points.patch_uv[first + q];
      cell[q] = basis_u.evaluate<Fixed>(uv.x(), 0, nu[q]) * spans_v + basis_v.evaluate<Fixed>(uv.y(), 0, nv[q]);
    }
    for (std::size_t q = 0; q < count; ++q) {
      const auto at_cell = static_cast<std::size_t>(cell[q]);
      if (!sums.touched(at_cell) && sums.doubles() + block > max_scratch && !sums.empty()) sums.drain(to_band);
      double* acc = sums.at(at_cell);
      for (int i = 0; i < p1; ++i) bu(i) = nu[q][static_cast<std::size_t>(i)], bv(i) = nv[q][static_cast<std::size_t>(i)];
      for (int i = 0, e = 0; i < p1; ++i)
        for (int k2 = i; k2 < p1; ++k2, ++e) cu(e) = bu(i) * bu(k2), cv(e) = bv(i) * bv(k2);
      Eigen::Map<Eigen::Matrix<double, M, M>>(acc, m, m).noalias() += cu * cv.transpose();
      // Nu_i Nv_j at i p1 + j: the columns of bv bu^T.
      Eigen::Matrix<double, P1, P1, 0, max_values, max_values> w = bv * bu.transpose();
      const Vec3& x = points.patch_positions[first + q];
      Eigen::Map<Eigen::Matrix<double, PP, 3>> rhs(acc + m * m, pp, 3);
      const auto flat = Eigen::Map<const Eigen::Matrix<double, PP, 1>>(w.data(), pp);
      for (int c = 0; c < 3; ++c) rhs.col(c) += x[c] * flat;
    }
  }
  sums.drain(to_band);
}

}  // namespace

//! The cubic case of accumulate_patch_points by moments. On a knot span the basis functions are
//! cubics in the centred local parameter c = t - 1/2, so the products U (Nu_i Nu_k) are sextics:
//! U = Du m(c), m(c) = (1, c, ..., c^6), and a cell's sum of U V^T is Du (sum m(c) m(d)^T) Dv^T.
//! Per point that is the 7 x 7 moments (49 products, against 100 for U V^T and the 2 x 4 cubics of
//! the basis values), and x times the 4 x 4 moments of degree 3 for the right-hand side; the cell's
//! sums are formed from them once, at the end. Centred, |c| <= 1/2 and a product's terms sum in
//! absolute value to at most its value's bound (1), so the moments lose no more to rounding than
//! the products did.
struct CubicMoments {
  static constexpr int p1 = 4, m = 10, k2 = 7, pp = 16;
  //! Per span: the basis functions' coefficients in c (C, row j the function, column i of c^i) and
  //! the products' (D, row e the product Nu_i Nu_k, i <= k, in row order; column a of c^a).
  std::vector<Eigen::Matrix4d> c;
  std::vector<Eigen::Matrix<double, m, k2>> d;

  explicit CubicMoments(const UniformBasis& basis) {
    const int spans = basis.n() - 3;
    c.resize(static_cast<std::size_t>(spans));
    d.resize(static_cast<std::size_t>(spans));
    for (int q = 0; q < spans; ++q) {
      const std::span<const double> t_power = basis.power_coefficients(q);  // [j * p1 + i]: t^i in N_(q + j)
      Eigen::Matrix4d& cc = c[static_cast<std::size_t>(q)];
      cc.setZero();
      // t^i = (c + 1/2)^i = sum_k binom(i, k) c^k 2^(k - i)
      for (int j = 0; j < p1; ++j)
        for (int i = 0; i < p1; ++i) {
          double binom = 1.0, half_power = std::ldexp(1.0, -i);
          for (int k = 0; k <= i; ++k) {
            cc(j, k) += t_power[static_cast<std::size_t>(j * p1 + i)] * binom * half_power;
            binom = binom * (i - k) / (k + 1);
            half_power *= 2.0;
          }
        }
      Eigen::Matrix<double, m, k2>& dd = d[static_cast<std::size_t>(q)];
      dd.setZero();
      for (int i = 0, e = 0; i < p1; ++i)
        for (int k = i; k < p1; ++k, ++e)
          for (int x = 0; x < p1; ++x)
            for (int y = 0; y < p1; ++y) dd(e, x + y) += cc(i, x) * cc(k, y);
    }
  }
};

namespace {

void accumulate_patch_moments(const UniformBasis& basis_u, const UniformBasis& basis_v, const CubicMoments& tables_u,
                              const CubicMoments& tables_v, const FitPoints& points, std::size_t begin, std::size_t end, double* a,
                              Vec3* r) {
  constexpr int p1 = CubicMoments::p1, m = CubicMoments::m, k2 = CubicMoments::k2, pp = CubicMoments::pp;
  const int spans_u = basis_u.n() - 3, spans_v = basis_v.n() - 3;
  // Per touched cell: the moments (7 x 7, column-major: (a, b) of c^a d^b at b * 7 + a), then per
  // coordinate x the 4 x 4 of x c^a d^b.
  CellSums sums(static_cast<std::size_t>(spans_u * spans_v), k2 * k2 + 3 * pp);
  sums.reserve(std::min<std::size_t>(static_cast<std::size_t>(spans_u * spans_v), end - begin));
  // Up to `group` consecutive points of one cell are added together (their monomials as the
  // columns of mu and mv, the cell's sums += mu mv^T), so that the cell's 97 sums are loaded and
  // stored once per group rather than once per point (consecutive points mostly share a cell: mesh
  // vertices in order): the stores, not the arithmetic, bound the loop.
  constexpr int group = 4;
  Eigen::Matrix<double, k2, group> mu, mv;
  Eigen::Matrix<double, pp, group> w;
  Eigen::Matrix<double, group, 3> xs;
  for (std::size_t k = begin; k < end;) {
    int g = 0, group_cell = 0;  // the group's cell: its first point's
    for (; g < group && k < end; ++g, ++k) {
      const Vec2& uv = points.patch_uv[k];
      double tu, tv;
      const int qu = basis_u.locate(uv.x(), tu), qv = basis_v.locate(uv.y(), tv);
      const int cell = qu * spans_v + qv;
      if (g == 0) group_cell = cell;
      else if (cell != group_cell) break;  // point k starts the next group
      mu(0, g) = 1.0, mv(0, g) = 1.0;
      mu(1, g) = tu - 0.5, mv(1, g) = tv - 0.5;
      for (int e = 2; e < k2; ++e) mu(e, g) = mu(e - 1, g) * mu(1, g), mv(e, g) = mv(e - 1, g) * mv(1, g);
      Eigen::Map<Eigen::Matrix4d>(w.col(g).data()).noalias() = mu.col(g).head<p1>() * mv.col(g).head<p1>().transpose();
      xs.row(g) = points.patch_positions[k].transpose();
    }
    double* acc = sums.at(static_cast<std::size_t>(group_cell));
    Eigen::Map<Eigen::Matrix<double, k2, k2>> moments(acc);
    Eigen::Map<Eigen::Matrix<double, pp, 3>> rhs(acc + k2 * k2);
    if (g == group) {
      moments.noalias() += mu * mv.transpose();
      rhs.noalias() += w * xs;
    } else {
      moments.noalias() += mu.leftCols(g) * mv.leftCols(g).transpose();
      rhs.noalias() += w.leftCols(g) * xs.topRows(g);
    }
  }
  const BandScatter band(3, basis_v.n(), a, r);
  sums.drain([&](std::size_t cell, const double* acc) {
    const int iu = static_cast<int>(cell) / spans_v, iv = static_cast<int>(cell) % spans_v;
    const auto& du = tables_u.d[static_cast<std::size_t>(iu)];
    const auto& dv = tables_v.d[static_cast<std::size_t>(iv)];
    const Eigen::Matrix<double, m, m> uv_sums = du * Eigen::Map<const Eigen::Matrix<double, k2, k2>>(acc) * dv.transpose();
    // x Nu_i Nv_j at row i p1 + j: (Cu X Cv^T)(i, j), so the column-major (Cv X^T Cu^T).
    Eigen::Matrix<double, pp, 3> rhs_sums;
    const Eigen::Matrix4d& cu = tables_u.c[static_cast<std::size_t>(iu)];
    const Eigen::Matrix4d& cv = tables_v.c[static_cast<std::size_t>(iv)];
    for (int c = 0; c < 3; ++c) {
      const Eigen::Map<const Eigen::Matrix4d> xm(acc + k2 * k2 + c * pp);
      const Eigen::Matrix4d o = cv * xm.transpose() * cu.transpose();
      rhs_sums.col(c) = Eigen::Map<const Eigen::Matrix<double, pp, 1>>(o.data());
    }
    band.add(iu, iv, uv_sums.data(), rhs_sums.data());
  });
}

}  // namespace

LocalAssembly::LocalAssembly(const UniformBasis& basis_u, const UniformBasis& basis_v)
    : basis_u_(basis_u),
      basis_v_(basis_v),
      moments_u_(basis_u.degree() == 3 ? std::make_unique<const CubicMoments>(basis_u) : nullptr),
      moments_v_(basis_v.degree() == 3 && &basis_v != &basis_u ? std::make_unique<const CubicMoments>(basis_v) : nullptr) {}

LocalAssembly::~LocalAssembly() = default;

void LocalAssembly::add_patch_points(const FitPoints& points, std::size_t begin, std::size_t end, double* a, Vec3* r) const {
  // Cubic points are summed by moments when a chunk has at least 16 points per knot cell on average:
  // each touched cell's moments cost about 1,600 multiply-adds to turn into products, which fewer
  // points do not repay.
  constexpr std::size_t moment_points_per_cell = 16;
  const int p = basis_u_.degree();
  const auto cells = static_cast<std::size_t>((basis_u_.n() - p) * (basis_v_.n() - p));
  if (p == 3 && end - begin >= moment_points_per_cell * cells)
    accumulate_patch_moments(basis_u_, basis_v_, *moments_u_, moments_v_ ? *moments_v_ : *moments_u_, points, begin, end, a, r);
  else if (p == 3) accumulate_patch_points<3>(basis_u_, basis_v_, points, begin, end, a, r);
  else accumulate_patch_points<0>(basis_u_, basis_v_, points, begin, end, a, r);
}

void LocalAssembly::add_curve_points(const FitPoints& points, std::size_t c, double* a, Vec3* r) const {
  const int p1 = basis_u_.degree() + 1;
  std::array<double, max_spline_degree + 1> nt{};
  for (std::size_t k = points.curve_begin[c]; k < points.curve_begin[c + 1]; ++k) {
    const int first = basis_u_.evaluate(points.curve_t[k], 0, nt);
    for (int i = 0; i < p1; ++i) {
      const auto row = static_cast<std::size_t>(first + i);
      r[row] += nt[static_cast<std::size_t>(i)] * points.curve_positions[k];
      for (int j = i; j < p1; ++j) a[row * static_cast<std::size_t>(p1) + static_cast<std::size_t>(j - i)] += nt[static_cast<std::size_t>(i)] * nt[static_cast<std::size_t>(j)];
    }
  }
}

}  // namespace meshfit::detail
