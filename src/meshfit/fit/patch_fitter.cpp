#include "meshfit/fit/patch_fitter.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"
#include "meshfit/spline/basis.h"
#include "meshfit/spline/knot_vector.h"

namespace meshfit {
namespace {

// Calls f(a, c, e) once for every pair of a patch's control points a = i*n + j, c = k*n + l whose
// supports overlap, with c at or after a in the half band (k = i..i+p, and l >= j when k == i),
// and e the pair's index in the patch's half-band storage ((p + 1) * (2p + 1) entries per row).
template <class F>
void for_each_half_band_pair(int n, int p, F&& f) {
  const int b = 2 * p + 1, half = (p + 1) * b;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int di = 0; di <= p; ++di)
        for (int dj = di == 0 ? 0 : -p; dj <= p; ++dj) {
          const int k = i + di, l = j + dj;
          if (k >= n || l < 0 || l >= n) continue;
          f(i * n + j, k * n + l, static_cast<std::size_t>((i * n + j) * half + di * b + (dj + p)));
        }
}

}  // namespace

int side_control_point(int side, int k, int n) {
  switch (side) {
    case 0: return k * n;
    case 1: return (n - 1) * n + k;
    case 2: return (n - 1 - k) * n + (n - 1);
    default: return n - 1 - k;
  }
}

ControlPointMap number_control_points(const FitInput& input, int n, int degree) {
  ControlPointMap map;
  map.degree = degree;
  map.n = n;
  std::vector<bool> used(input.n_curves(), false);
  for (const auto& sides : input.patch_sides)
    for (const PatchSide& s : sides) used[s.curve.index()] = true;
  std::int32_t next = 0;
  std::map<std::int32_t, std::int32_t> corner;  // corner vertex -> unknown
  auto corner_unknown = [&](Vertex v) {
    auto [it, inserted] = corner.try_emplace(v.value(), next);
    if (inserted) ++next;
    return it->second;
  };
  map.curve.resize(input.n_curves());
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    if (!used[c]) continue;
    map.curve[c].assign(static_cast<std::size_t>(n), -1);
    map.curve[c].front() = corner_unknown(input.curve_vertices[c].front());
    map.curve[c].back() = corner_unknown(input.curve_vertices[c].back());
  }
  map.n_corners = static_cast<std::size_t>(next);
  for (std::size_t c = 0; c < input.n_curves(); ++c)
    for (int k = 1; used[c] && k + 1 < n; ++k) map.curve[c][static_cast<std::size_t>(k)] = next++;
  map.patch.resize(input.n_patches());
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    auto& local = map.patch[p];
    local.assign(static_cast<std::size_t>(n * n), -1);
    for (int side = 0; side < 4; ++side) {
      const PatchSide& s = input.patch_sides[p][static_cast<std::size_t>(side)];
      for (int k = 0; k < n; ++k) {
        const int ck = s.forward ? k : n - 1 - k;
        local[static_cast<std::size_t>(side_control_point(side, k, n))] = map.curve[s.curve.index()][static_cast<std::size_t>(ck)];
      }
    }
    for (int i = 1; i + 1 < n; ++i)
      for (int j = 1; j + 1 < n; ++j) local[static_cast<std::size_t>(i * n + j)] = next++;
  }
  map.n_unknowns = static_cast<std::size_t>(next);
  return map;
}

namespace {

//! Gauss-Legendre nodes and weights on [0,1] with m points (exact for degree 2m - 1).
void gauss_legendre(int m, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(static_cast<std::size_t>(m), 0.0);
  weights.assign(static_cast<std::size_t>(m), 0.0);
  for (int i = 0; i < m; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (m + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= m; ++k) {
        const double pk = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = pk;
      }
      if (m == 1) p1 = x, p0 = 1.0;
      dp = m * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    nodes[static_cast<std::size_t>(i)] = 0.5 * (1 - x);
    weights[static_cast<std::size_t>(i)] = 1.0 / ((1 - x * x) * dp * dp);  // 2 / ((1-x^2) P'^2), halved for [0,1]
  }
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

//! Adds knot cells' sums to the half band `a` and right-hand side `r` of a patch (n x n control
//! points, degree p). A cell's `uv` are the m x m sums U V^T (column-major, m = (p+1)(p+2)/2, U the
//! distinct products Nu_i Nu_k for i <= k in row order, V likewise in v) and its `rhs` the sums of
//! x Nu_i Nv_j, pp x 3 column-major with row i (p + 1) + j (pp = (p+1)^2).
class BandScatter {
 public:
  BandScatter(int p, int n, double* a, Vec3* r) : p_(p), n_(n), a_(a), r_(r) {
    for (int i = 0, e = 0; i <= p; ++i)
      for (int k = i; k <= p; ++k) tri_[static_cast<std::size_t>(i * (p + 1) + k)] = e++;
  }
  void add(int iu, int iv, const double* uv, const double* rhs) const {
    const int p = p_, p1 = p + 1, b = 2 * p + 1, half = p1 * b, m = p1 * (p1 + 1) / 2, pp = p1 * p1;
    const int* tri = tri_.data();  // tri[i * p1 + k] (i <= k): index of Nu_i Nu_k among the m products
    for (int i = 0; i < p1; ++i)
      for (int j = 0; j < p1; ++j) {
        const std::ptrdiff_t row = (iu + i) * n_ + (iv + j);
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
  int p_, n_;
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
void accumulate_patch_points(const UniformBasis& basis, const FitPoints& points, std::size_t begin, std::size_t end,
                             double* a, Vec3* r) {
  constexpr int max_p1 = max_spline_degree + 1, max_m = max_p1 * (max_p1 + 1) / 2;
  // Compile-time sizes for a fixed degree, else run-time sizes within the largest degree's.
  constexpr int P1 = Fixed > 0 ? Fixed + 1 : Eigen::Dynamic, M = Fixed > 0 ? (Fixed + 1) * (Fixed + 2) / 2 : Eigen::Dynamic;
  constexpr int PP = Fixed > 0 ? (Fixed + 1) * (Fixed + 1) : Eigen::Dynamic;
  constexpr int max_products = Fixed > 0 ? M : max_m, max_values = Fixed > 0 ? P1 : max_p1;
  using Products = Eigen::Matrix<double, M, 1, 0, max_products, 1>;
  using Values = Eigen::Matrix<double, P1, 1, 0, max_values, 1>;
  const int p = Fixed > 0 ? Fixed : basis.degree(), p1 = p + 1, n = basis.n(), spans = n - p;
  const int m = p1 * (p1 + 1) / 2, pp = p1 * p1;
  // Per cell: U V^T (m x m, column-major), then the right-hand side, pp x 3 column-major (row i p1 + j).
  const std::size_t block = static_cast<std::size_t>(m * m + 3 * pp);
  CellSums sums(static_cast<std::size_t>(spans * spans), block);
  const BandScatter band(p, n, a, r);
  auto to_band = [&](std::size_t cell, const double* acc) {
    band.add(static_cast<int>(cell) / spans, static_cast<int>(cell) % spans, acc, acc + m * m);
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
      cell[q] = basis.evaluate<Fixed>(uv.x(), 0, nu[q]) * spans + basis.evaluate<Fixed>(uv.y(), 0, nv[q]);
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

void accumulate_patch_moments(const UniformBasis& basis, const CubicMoments& tables, const FitPoints& points, std::size_t begin,
                              std::size_t end, double* a, Vec3* r) {
  constexpr int p1 = CubicMoments::p1, m = CubicMoments::m, k2 = CubicMoments::k2, pp = CubicMoments::pp;
  const int n = basis.n(), spans = n - 3;
  // Per touched cell: the moments (7 x 7, column-major: (a, b) of c^a d^b at b * 7 + a), then per
  // coordinate x the 4 x 4 of x c^a d^b.
  CellSums sums(static_cast<std::size_t>(spans * spans), k2 * k2 + 3 * pp);
  sums.reserve(std::min<std::size_t>(static_cast<std::size_t>(spans * spans), end - begin));
  // Up to `group` consecutive points of one cell are added together (their monomials as the
  // columns of mu and mv, the cell's sums += mu mv^T), so that the cell's 97 sums are loaded and
  // stored once per group rather than once per point (consecutive points mostly share a cell: mesh
  // vertices in order). On issue 6's patch (BM_fit_assembly_solve/141, 8 alternating bursts) 0.43
  // -> 0.37 ms minimum, 0.52 -> 0.48 median, for 8 % more instructions: the stores bounded the loop.
  constexpr int group = 4;
  Eigen::Matrix<double, k2, group> mu, mv;
  Eigen::Matrix<double, pp, group> w;
  Eigen::Matrix<double, group, 3> xs;
  for (std::size_t k = begin; k < end;) {
    int g = 0, group_cell = 0;  // the group's cell: its first point's
    for (; g < group && k < end; ++g, ++k) {
      const Vec2& uv = points.patch_uv[k];
      double tu, tv;
      const int qu = basis.locate(uv.x(), tu), qv = basis.locate(uv.y(), tv);
      const int cell = qu * spans + qv;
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
  const BandScatter band(3, n, a, r);
  sums.drain([&](std::size_t cell, const double* acc) {
    const int iu = static_cast<int>(cell) / spans, iv = static_cast<int>(cell) % spans;
    const auto& du = tables.d[static_cast<std::size_t>(iu)];
    const auto& dv = tables.d[static_cast<std::size_t>(iv)];
    const Eigen::Matrix<double, m, m> uv_sums = du * Eigen::Map<const Eigen::Matrix<double, k2, k2>>(acc) * dv.transpose();
    // x Nu_i Nv_j at row i p1 + j: (Cu X Cv^T)(i, j), so the column-major (Cv X^T Cu^T).
    Eigen::Matrix<double, pp, 3> rhs_sums;
    const Eigen::Matrix4d& cu = tables.c[static_cast<std::size_t>(iu)];
    const Eigen::Matrix4d& cv = tables.c[static_cast<std::size_t>(iv)];
    for (int c = 0; c < 3; ++c) {
      const Eigen::Map<const Eigen::Matrix4d> xm(acc + k2 * k2 + c * pp);
      const Eigen::Matrix4d o = cv * xm.transpose() * cu.transpose();
      rhs_sums.col(c) = Eigen::Map<const Eigen::Matrix<double, pp, 1>>(o.data());
    }
    band.add(iu, iv, uv_sums.data(), rhs_sums.data());
  });
}

}  // namespace

std::array<std::vector<double>, 3> basis_gram_matrices(int degree, int n) {
  const std::vector<double> knots = clamped_uniform_knots(degree, n);
  std::array<std::vector<double>, 3> gram;
  for (auto& g : gram) g.assign(static_cast<std::size_t>(n * n), 0.0);
  std::vector<double> nodes, weights;
  gauss_legendre(degree + 1, nodes, weights);
  const int p1 = degree + 1;
  std::vector<double> ders(static_cast<std::size_t>(3 * p1));
  for (int span = degree; span < n; ++span) {
    const double a = knots[static_cast<std::size_t>(span)], b = knots[static_cast<std::size_t>(span + 1)];
    if (!(b > a)) continue;
    for (std::size_t q = 0; q < nodes.size(); ++q) {
      const double u = a + (b - a) * nodes[q], w = (b - a) * weights[q];
      basis_derivatives(knots, degree, span, u, 2, ders);
      for (int d = 0; d < 3; ++d)
        for (int r = 0; r < p1; ++r)
          for (int s = 0; s < p1; ++s)
            gram[static_cast<std::size_t>(d)][static_cast<std::size_t>((span - degree + r) * n + (span - degree + s))] +=
                w * (ders[static_cast<std::size_t>(d * p1 + r)] * ders[static_cast<std::size_t>(d * p1 + s)]);
    }
  }
  return gram;
}

PatchFitter::PatchFitter(ControlPointMap map, const FitPoints& points, double smoothing, FixedUnknowns fixed)
    : map_(std::move(map)), band_(2 * map_.degree + 1), basis_(map_.degree, map_.n, 0), fixed_(std::move(fixed)) {
  const int n = map_.n, p = map_.degree;
  const std::size_t n_patches = map_.patch.size(), n_curves = map_.curve.size();
  // Fairness weights: smoothing times the patch's points (inside and on its sides) per unit domain area.
  lambda_.assign(n_patches, 0.0);
  for (std::size_t q = 0; q < n_patches; ++q) lambda_[q] = static_cast<double>(points.patch_begin[q + 1] - points.patch_begin[q]);
  // Curve points count for both patches of the curve: find them through the shared unknowns.
  {
    std::vector<std::vector<std::size_t>> curve_patches(n_curves);
    std::map<std::pair<std::int32_t, std::int32_t>, std::size_t> curve_of_ends;
    for (std::size_t c = 0; c < n_curves; ++c)
      if (!map_.curve[c].empty() && n > 2) curve_of_ends.emplace(std::pair{map_.curve[c][1], map_.curve[c][1]}, c);
    for (std::size_t q = 0; q < n_patches; ++q)
      for (int side = 0; side < 4; ++side) {
        const std::int32_t g = map_.patch[q][static_cast<std::size_t>(side_control_point(side, 1, n))];
        if (auto it = curve_of_ends.find({g, g}); it != curve_of_ends.end()) curve_patches[it->second].push_back(q);
      }
    for (std::size_t c = 0; c < n_curves; ++c)
      for (const std::size_t q : curve_patches[c])
        lambda_[q] += static_cast<double>(points.curve_begin[c + 1] - points.curve_begin[c]);
  }
  // lambda_p = smoothing * N_p * h^4 (h = 1 / (n - degree), the knot spacing): the fairness term's
  // diagonal is then about `smoothing` times the data term's whatever n, the point count or the scale.
  const double h = 1.0 / (n - p);
  for (double& l : lambda_) l *= smoothing * h * h * h * h;

  // Thin-plate band of one patch: K_(ij)(kl) = G2_ik G0_jl + 2 G1_ik G1_jl + G0_ik G2_jl.
  const auto gram = basis_gram_matrices(p, n);
  // Half band as the data term (see solve).
  fairness_.assign(static_cast<std::size_t>(n * n * half_band()), 0.0);
  for_each_half_band_pair(n, p, [&](int a, int c, std::size_t e) {
    // a = (i, j), c = (k, l): G_ik and G_jl.
    const auto ik = static_cast<std::size_t>((a / n) * n + c / n), jl = static_cast<std::size_t>((a % n) * n + c % n);
    fairness_[e] = gram[2][ik] * gram[0][jl] + 2 * gram[1][ik] * gram[1][jl] + gram[0][ik] * gram[2][jl];
  });

  // Static condensation: each patch's interior unknowns (numbered last, (n-2)^2 per patch in local
  // order) couple only to that patch, so they are eliminated per patch with a dense Cholesky
  // factorization and only the boundary unknowns (corners and curves) form the sparse system.
  const int m_interior = (n - 2) * (n - 2);
  n_boundary_ = map_.n_unknowns - n_patches * static_cast<std::size_t>(std::max(m_interior, 0));
  condensed_ = n > 2 && m_interior <= max_condensed_interior;
  fixed_index_.assign(n_boundary_, -1);
  if (fixed_.values.size() != fixed_.unknowns.size()) throw InvalidInputError("fit: fixed unknowns and their values differ in number");
  for (std::size_t k = 0; k < fixed_.unknowns.size(); ++k) {
    const std::int32_t g = fixed_.unknowns[k];
    std::ostringstream m;
    if (g < 0 || static_cast<std::size_t>(g) >= n_boundary_) m << "fit: fixed unknown " << g << " is not a corner or curve unknown (0.." << n_boundary_ << ")";
    else if (fixed_index_[static_cast<std::size_t>(g)] >= 0) m << "fit: unknown " << g << " is fixed twice";
    else if (!fixed_.values[k].allFinite()) m << "fit: fixed unknown " << g << " has a value that is not finite";
    if (!m.str().empty()) throw InvalidInputError(m.str());
    fixed_index_[static_cast<std::size_t>(g)] = static_cast<std::int32_t>(k);
  }
  for (std::size_t q = 0; q < n_patches && condensed_; ++q)
    for (int i = 1; i + 1 < n; ++i)
      for (int j = 1; j + 1 < n; ++j)
        if (static_cast<std::size_t>(map_.patch[q][static_cast<std::size_t>(i * n + j)]) !=
            n_boundary_ + q * static_cast<std::size_t>(m_interior) + static_cast<std::size_t>((i - 1) * (n - 2) + (j - 1)))
          condensed_ = false;
  for (std::size_t q = 0; q < n_patches && condensed_; ++q) {  // one unknown per local boundary control point
    std::vector<std::int32_t> ids;
    for (int a = 0; a < n * n; ++a)
      if (a / n == 0 || a / n == n - 1 || a % n == 0 || a % n == n - 1) ids.push_back(map_.patch[q][static_cast<std::size_t>(a)]);
    std::sort(ids.begin(), ids.end());
    condensed_ = std::adjacent_find(ids.begin(), ids.end()) == ids.end();
  }
  if (condensed_) {
    for (int a = 0; a < n * n; ++a)
      (a / n == 0 || a / n == n - 1 || a % n == 0 || a % n == n - 1 ? boundary_local_ : interior_local_).push_back(a);
  }

  // Sparsity pattern (lower triangle) and the slots of every local band entry.
  std::vector<Eigen::Triplet<double, std::int32_t>> triplets;
  auto add_pair = [&](std::int32_t r, std::int32_t c) {
    if (r >= c) triplets.emplace_back(r, c, 0.0);
  };
  if (condensed_) {
    for (std::size_t q = 0; q < n_patches; ++q)
      for (const int a : boundary_local_)
        for (const int b2 : boundary_local_)
          add_pair(map_.patch[q][static_cast<std::size_t>(a)], map_.patch[q][static_cast<std::size_t>(b2)]);
  }
  for (std::size_t q = 0; q < n_patches && !condensed_; ++q)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int di = -p; di <= p; ++di)
          for (int dj = -p; dj <= p; ++dj) {
            const int k = i + di, l = j + dj;
            if (k < 0 || k >= n || l < 0 || l >= n) continue;
            add_pair(map_.patch[q][static_cast<std::size_t>(i * n + j)], map_.patch[q][static_cast<std::size_t>(k * n + l)]);
          }
  for (std::size_t c = 0; c < n_curves; ++c)
    for (int i = 0; i < n && !map_.curve[c].empty(); ++i)
      for (int d = -p; d <= p; ++d) {
        const int k = i + d;
        if (k < 0 || k >= n) continue;
        add_pair(map_.curve[c][static_cast<std::size_t>(i)], map_.curve[c][static_cast<std::size_t>(k)]);
      }
  const auto size = static_cast<Eigen::Index>(condensed_ ? n_boundary_ : map_.n_unknowns);
  matrix_.resize(size, size);
  matrix_.setFromTriplets(triplets.begin(), triplets.end());
  matrix_.makeCompressed();
  // Slot of the unordered pair {r, c} in the lower triangle.
  auto slot = [&](std::int32_t r, std::int32_t c) -> std::int32_t {
    if (r < c) std::swap(r, c);
    const int* begin = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[c];
    const int* end = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[c + 1];
    const int* it = std::lower_bound(begin, end, r);
    MESHFIT_ENSURE(it != end && *it == r, "normal matrix pattern misses an entry");
    return static_cast<std::int32_t>(it - matrix_.innerIndexPtr());
  };
  // The local systems are symmetric: only the half band (k, l) >= (i, j) in local order is
  // accumulated, each off-diagonal entry standing for its mirror too. Where both local control
  // points are one unknown (a patch with a curve on two of its sides), the entry lands on the
  // diagonal twice.
  const int half = half_band();
  if (condensed_) {
    const std::size_t nbl = boundary_local_.size();
    patch_slots_.resize(n_patches);
    for (std::size_t q = 0; q < n_patches; ++q) {
      auto& slots = patch_slots_[q];  // lower triangle of the local boundary block: (a, b), b <= a, at a * nbl + b
      slots.assign(nbl * nbl, -1);
      for (std::size_t a = 0; a < nbl; ++a)
        for (std::size_t b2 = 0; b2 <= a; ++b2)
          slots[a * nbl + b2] = slot(map_.patch[q][static_cast<std::size_t>(boundary_local_[a])], map_.patch[q][static_cast<std::size_t>(boundary_local_[b2])]);
    }
  }
  patch_slots_.resize(n_patches);
  patch_twice_.resize(n_patches);
  for (std::size_t q = 0; q < n_patches && !condensed_; ++q) {
    auto& slots = patch_slots_[q];
    slots.assign(static_cast<std::size_t>(n * n * half), -1);
    for_each_half_band_pair(n, p, [&](int a, int c, std::size_t e) {
      const std::int32_t g = map_.patch[q][static_cast<std::size_t>(a)], other = map_.patch[q][static_cast<std::size_t>(c)];
      slots[e] = slot(g, other);
      if (g == other && a != c) patch_twice_[q].push_back(static_cast<std::int32_t>(e));
    });
  }
  // The entries in a fixed unknown's row or column (all rows of matrix_ below n_boundary_ hold it).
  for (Eigen::Index c = 0; c < matrix_.outerSize() && !fixed_.empty(); ++c)
    for (Eigen::Index k = matrix_.outerIndexPtr()[c]; k < matrix_.outerIndexPtr()[c + 1]; ++k) {
      const std::int32_t r = matrix_.innerIndexPtr()[k];
      const bool fixed_r = static_cast<std::size_t>(r) < n_boundary_ && fixed_index_[static_cast<std::size_t>(r)] >= 0;
      const bool fixed_c = static_cast<std::size_t>(c) < n_boundary_ && fixed_index_[static_cast<std::size_t>(c)] >= 0;
      if (fixed_r || fixed_c) fixed_entries_.push_back({static_cast<std::int32_t>(k), r, static_cast<std::int32_t>(c)});
    }
  curve_slots_.resize(n_curves);
  curve_twice_.resize(n_curves);
  for (std::size_t c = 0; c < n_curves; ++c) {
    if (map_.curve[c].empty()) continue;
    auto& slots = curve_slots_[c];
    slots.assign(static_cast<std::size_t>(n * (p + 1)), -1);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d <= p && i + d < n; ++d) {
        const std::int32_t g = map_.curve[c][static_cast<std::size_t>(i)], other = map_.curve[c][static_cast<std::size_t>(i + d)];
        const auto e = static_cast<std::size_t>(i * (p + 1) + d);
        slots[e] = slot(g, other);
        if (g == other && d != 0) curve_twice_[c].push_back(static_cast<std::int32_t>(e));  // a closed curve with n <= degree + 1
      }
  }
}

std::vector<Vec3> PatchFitter::solve(const FitPoints& points) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = map_.n, p = map_.degree, p1 = p + 1, half = half_band();
  const std::size_t n_patches = map_.patch.size(), n_curves = map_.curve.size();
  const std::size_t patch_band = static_cast<std::size_t>(n * n * half), curve_band = static_cast<std::size_t>(n * p1);

  // Cubic points are summed by moments when a chunk has at least 16 points per knot cell on average:
  // each touched cell's moments cost about 1,600 multiply-adds to turn into products, which fewer
  // points do not repay (callgrind, the assembly of `meshfit fit bunny00.off`, 342 patches of about
  // 220 points on 25 cells: 2.13 G instructions by moments alone, 1.65 G with this rule, 1.65 G by
  // products alone; issue 6's chunks of 2,048 points on 49 cells take the moments).
  constexpr std::size_t moment_points_per_cell = 16;
  const auto cells = static_cast<std::size_t>((n - p) * (n - p));
  const std::optional<CubicMoments> moments = p == 3 ? std::optional<CubicMoments>(std::in_place, basis_) : std::nullopt;
  auto accumulate_patch = [&](std::size_t begin, std::size_t end, double* a, Vec3* r) {
    if (p == 3 && end - begin >= moment_points_per_cell * cells) accumulate_patch_moments(basis_, *moments, points, begin, end, a, r);
    else if (p == 3) accumulate_patch_points<3>(basis_, points, begin, end, a, r);
    else accumulate_patch_points<0>(basis_, points, begin, end, a, r);
  };
  // Per patch, in parallel; a patch with many points is summed over fixed chunks of points (the
  // same chunks for any thread count) in chunk order, so results do not depend on the threads.
  patch_a_.resize(n_patches);
  patch_r_.resize(n_patches);
  curve_a_.resize(n_curves);
  curve_r_.resize(n_curves);
  tbb::parallel_for(std::size_t{0}, n_patches, [&](std::size_t q) {
    auto& a = patch_a_[q];
    auto& r = patch_r_[q];
    a.assign(patch_band, 0.0);
    r.assign(static_cast<std::size_t>(n * n), Vec3::Zero());
    const std::size_t begin = points.patch_begin[q], end = points.patch_begin[q + 1];
    const std::size_t n_chunks = (end - begin + chunk_points - 1) / chunk_points;
    if (n_chunks <= 1) {
      accumulate_patch(begin, end, a.data(), r.data());
    } else {
      std::vector<std::vector<double>> chunk_a(n_chunks);
      std::vector<std::vector<Vec3>> chunk_r(n_chunks);
      tbb::parallel_for(std::size_t{0}, n_chunks, [&](std::size_t c) {
        chunk_a[c].assign(patch_band, 0.0);
        chunk_r[c].assign(static_cast<std::size_t>(n * n), Vec3::Zero());
        accumulate_patch(begin + c * chunk_points, std::min(end, begin + (c + 1) * chunk_points), chunk_a[c].data(), chunk_r[c].data());
      });
      for (std::size_t c = 0; c < n_chunks; ++c) {
        for (std::size_t e = 0; e < patch_band; ++e) a[e] += chunk_a[c][e];
        for (std::size_t e = 0; e < r.size(); ++e) r[e] += chunk_r[c][e];
      }
    }
    const double lambda = lambda_[q];
    if (lambda != 0)
      for (std::size_t e = 0; e < patch_band; ++e) a[e] += lambda * fairness_[e];
  });
  tbb::parallel_for(std::size_t{0}, n_curves, [&](std::size_t c) {
    if (map_.curve[c].empty()) return;
    auto& a = curve_a_[c];
    auto& r = curve_r_[c];
    a.assign(curve_band, 0.0);
    r.assign(static_cast<std::size_t>(n), Vec3::Zero());
    std::array<double, max_spline_degree + 1> nt{};
    for (std::size_t k = points.curve_begin[c]; k < points.curve_begin[c + 1]; ++k) {
      const int first = basis_.evaluate(points.curve_t[k], 0, nt);
      for (int i = 0; i < p1; ++i) {
        const auto row = static_cast<std::size_t>(first + i);
        r[row] += nt[static_cast<std::size_t>(i)] * points.curve_positions[k];
        for (int j = i; j < p1; ++j) a[row * static_cast<std::size_t>(p1) + static_cast<std::size_t>(j - i)] += nt[static_cast<std::size_t>(i)] * nt[static_cast<std::size_t>(j)];
      }
    }
  });
  if (condensed_) return solve_condensed(t0);
  // Sum into the global system in a fixed order.
  double* values = matrix_.valuePtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(static_cast<Eigen::Index>(map_.n_unknowns), 3);
  for (std::size_t q = 0; q < n_patches; ++q) {
    const auto& slots = patch_slots_[q];
    const auto& a = patch_a_[q];
    for (std::size_t e = 0; e < patch_band; ++e)
      if (slots[e] >= 0) values[slots[e]] += a[e];
    for (const std::int32_t e : patch_twice_[q]) values[slots[static_cast<std::size_t>(e)]] += a[static_cast<std::size_t>(e)];
    for (std::size_t k = 0; k < patch_r_[q].size(); ++k) rhs.row(map_.patch[q][k]) += patch_r_[q][k].transpose();
  }
  add_curves(values, rhs);
  eliminate_fixed(rhs);
  assembly_seconds_ = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  const Eigen::MatrixX3d x = factorize_and_solve(rhs);
  solve_seconds_ = seconds_since(t1);
  std::vector<Vec3> result(map_.n_unknowns);
  for (std::size_t k = 0; k < result.size(); ++k) result[k] = x.row(static_cast<Eigen::Index>(k)).transpose();
  for (std::size_t k = 0; k < fixed_.unknowns.size(); ++k) result[static_cast<std::size_t>(fixed_.unknowns[k])] = fixed_.values[k];
  return result;
}

SolverError PatchFitter::not_positive_definite() const {
  std::ostringstream m;
  m << "fit: the normal matrix (" << map_.n_unknowns << " unknowns, " << map_.n << "x" << map_.n
    << " control points per patch) is not positive definite: too few points for the control points; "
       "use fewer control points or a positive smoothing";
  return SolverError(m.str());
}

void PatchFitter::eliminate_fixed(Eigen::MatrixX3d& rhs) {
  if (fixed_.empty()) return;
  double* values = matrix_.valuePtr();
  auto fixed_value = [&](std::int32_t g) -> const Vec3* {
    if (static_cast<std::size_t>(g) >= n_boundary_ || fixed_index_[static_cast<std::size_t>(g)] < 0) return nullptr;
    return &fixed_.values[static_cast<std::size_t>(fixed_index_[static_cast<std::size_t>(g)])];
  };
  // A_free,fixed x_fixed to the right-hand side (both triangles: each stored entry is also its
  // mirror), in the fixed order of the entries; then identity rows and columns.
  for (const FixedEntry& e : fixed_entries_) {
    const Vec3* xr = fixed_value(e.row);
    const Vec3* xc = fixed_value(e.col);
    if (e.row != e.col) {
      if (xr && !xc) rhs.row(e.col) -= values[e.slot] * xr->transpose();
      if (xc && !xr) rhs.row(e.row) -= values[e.slot] * xc->transpose();
    }
    values[e.slot] = e.row == e.col ? 1.0 : 0.0;
  }
  for (std::size_t k = 0; k < fixed_.unknowns.size(); ++k) rhs.row(fixed_.unknowns[k]) = fixed_.values[k].transpose();
}

void PatchFitter::add_curves(double* values, Eigen::MatrixX3d& rhs) const {
  const std::size_t curve_band = static_cast<std::size_t>(map_.n * (map_.degree + 1));
  for (std::size_t c = 0; c < map_.curve.size(); ++c) {
    if (map_.curve[c].empty()) continue;
    const auto& slots = curve_slots_[c];
    for (std::size_t e = 0; e < curve_band; ++e)
      if (slots[e] >= 0) values[slots[e]] += curve_a_[c][e];
    for (const std::int32_t e : curve_twice_[c]) values[slots[static_cast<std::size_t>(e)]] += curve_a_[c][static_cast<std::size_t>(e)];
    for (std::size_t k = 0; k < curve_r_[c].size(); ++k) rhs.row(map_.curve[c][k]) += curve_r_[c][k].transpose();
  }
}

Eigen::MatrixX3d PatchFitter::factorize_and_solve(const Eigen::MatrixX3d& rhs) {
  if (!cholesky_.analyzed()) cholesky_.analyze_pattern(matrix_);
  if (!cholesky_.factorize(matrix_)) throw not_positive_definite();
  Eigen::MatrixX3d x = cholesky_.solve(rhs);
  if (!x.allFinite()) throw SolverError("fit: the least-squares solution is not finite");
  return x;
}

std::vector<Vec3> PatchFitter::solve_condensed(std::chrono::steady_clock::time_point t0) {
  const int n = map_.n, p = map_.degree;
  const std::size_t n_patches = map_.patch.size();
  const auto nn = static_cast<Eigen::Index>(n * n);
  const auto nbl = static_cast<Eigen::Index>(boundary_local_.size()), ni = static_cast<Eigen::Index>(interior_local_.size());
  // Per patch: the dense local system from the half band, interior unknowns first, its interior
  // eliminated: D_II = L L^T, X = L^-1 D_IB, y = L^-1 r_I, Schur complement D_BB - X^T X (lower
  // triangle), reduced right-hand side r_B - X^T y.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(nn));
  for (Eigen::Index k = 0; k < ni; ++k) order[static_cast<std::size_t>(interior_local_[static_cast<std::size_t>(k)])] = k;
  for (Eigen::Index k = 0; k < nbl; ++k) order[static_cast<std::size_t>(boundary_local_[static_cast<std::size_t>(k)])] = ni + k;
  condensed_l_.resize(n_patches);
  condensed_x_.resize(n_patches);
  condensed_y_.resize(n_patches);
  std::vector<Eigen::MatrixXd> schur(n_patches);
  std::vector<Eigen::MatrixX3d> reduced_rhs(n_patches);
  std::vector<char> failed(n_patches, 0);
  tbb::parallel_for(std::size_t{0}, n_patches, [&](std::size_t q) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(nn, nn);
    const auto& a = patch_a_[q];
    for_each_half_band_pair(n, p, [&](int x, int y, std::size_t e) {
      d(order[static_cast<std::size_t>(x)], order[static_cast<std::size_t>(y)]) = d(order[static_cast<std::size_t>(y)], order[static_cast<std::size_t>(x)]) = a[e];
    });
    Eigen::MatrixX3d r(nn, 3);
    for (Eigen::Index k = 0; k < nn; ++k) r.row(order[static_cast<std::size_t>(k)]) = patch_r_[q][static_cast<std::size_t>(k)].transpose();
    Eigen::Ref<Eigen::MatrixXd> d_ii = d.topLeftCorner(ni, ni);
    const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(d_ii);
    if (llt.info() != Eigen::Success) {
      failed[q] = 1;
      return;
    }
    const auto l = d.topLeftCorner(ni, ni).triangularView<Eigen::Lower>();
    auto x = d.topRightCorner(ni, nbl);
    auto y = r.topRows(ni);
    l.solveInPlace(x);
    l.solveInPlace(y);
    d.bottomRightCorner(nbl, nbl).selfadjointView<Eigen::Lower>().rankUpdate(x.transpose(), -1.0);
    schur[q] = d.bottomRightCorner(nbl, nbl);
    reduced_rhs[q] = r.bottomRows(nbl) - x.transpose() * y;
    condensed_l_[q] = d.topLeftCorner(ni, ni);
    condensed_x_[q] = x;
    condensed_y_[q] = y;
  });
  if (std::find(failed.begin(), failed.end(), 1) != failed.end()) throw not_positive_definite();
  // The boundary system, summed in a fixed order.
  double* values = matrix_.valuePtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(static_cast<Eigen::Index>(n_boundary_), 3);
  for (std::size_t q = 0; q < n_patches; ++q) {
    const auto& slots = patch_slots_[q];
    for (Eigen::Index a = 0; a < nbl; ++a) {
      for (Eigen::Index c = 0; c <= a; ++c) values[slots[static_cast<std::size_t>(a * nbl + c)]] += schur[q](a, c);
      rhs.row(map_.patch[q][static_cast<std::size_t>(boundary_local_[static_cast<std::size_t>(a)])]) += reduced_rhs[q].row(a);
    }
  }
  add_curves(values, rhs);
  eliminate_fixed(rhs);
  assembly_seconds_ = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  Eigen::MatrixX3d xb = factorize_and_solve(rhs);
  for (std::size_t k = 0; k < fixed_.unknowns.size(); ++k) xb.row(fixed_.unknowns[k]) = fixed_.values[k].transpose();
  std::vector<Vec3> result(map_.n_unknowns);
  for (std::size_t k = 0; k < n_boundary_; ++k) result[k] = xb.row(static_cast<Eigen::Index>(k)).transpose();
  // Interiors: x_I = y - X x_B, per patch.
  tbb::parallel_for(std::size_t{0}, n_patches, [&](std::size_t q) {
    Eigen::MatrixX3d local_b(nbl, 3);
    for (Eigen::Index a = 0; a < nbl; ++a)
      local_b.row(a) = xb.row(map_.patch[q][static_cast<std::size_t>(boundary_local_[static_cast<std::size_t>(a)])]);
    Eigen::MatrixX3d xi = condensed_y_[q] - condensed_x_[q] * local_b;
    condensed_l_[q].triangularView<Eigen::Lower>().transpose().solveInPlace(xi);
    for (Eigen::Index k = 0; k < ni; ++k)
      result[static_cast<std::size_t>(map_.patch[q][static_cast<std::size_t>(interior_local_[static_cast<std::size_t>(k)])])] = xi.row(k).transpose();
  });
  solve_seconds_ = seconds_since(t1);
  for (const Vec3& x : result)
    if (!x.allFinite()) throw SolverError("fit: the least-squares solution is not finite");
  return result;
}

}  // namespace meshfit
