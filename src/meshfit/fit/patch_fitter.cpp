#include "meshfit/fit/patch_fitter.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <deque>
#include <map>
#include <sstream>

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include "meshfit/core/stopwatch.h"
#include "meshfit/core/assert.h"
#include "meshfit/core/cancel.h"
#include "meshfit/core/error.h"
#include "meshfit/fit/patch_assembly.h"
#include "meshfit/fit/thin_plate.h"

namespace meshfit {
namespace {

using detail::for_each_half_band_pair;

//! lambda_p = smoothing * N_p * h_u^2 h_v^2 per patch (see PatchFitter).
std::vector<double> patch_fairness_weights(const ControlPointMap& map, const FitPoints& points, double smoothing, double min_weight_points) {
  const int p = map.degree;
  const std::size_t n_patches = map.patch.size(), n_curves = map.curve.size();
  // Smoothing times the patch's points (inside and on its sides) per unit domain area.
  std::vector<double> lambda(n_patches, 0.0);
  for (std::size_t q = 0; q < n_patches; ++q) lambda[q] = static_cast<double>(points.patch_begin[q + 1] - points.patch_begin[q]);
  // Curve points count for both patches of the curve: find them through the shared unknowns.
  {
    std::vector<std::vector<std::size_t>> curve_patches(n_curves);
    std::map<std::pair<std::int32_t, std::int32_t>, std::size_t> curve_of_ends;
    for (std::size_t c = 0; c < n_curves; ++c)
      if (map.curve[c].size() > 2) curve_of_ends.emplace(std::pair{map.curve[c][1], map.curve[c][1]}, c);
    for (std::size_t q = 0; q < n_patches; ++q)
      for (int side = 0; side < 4; ++side) {
        const std::int32_t g = map.patch[q][static_cast<std::size_t>(side_control_point(side, 1, map.n_u(q), map.n_v(q)))];
        if (auto it = curve_of_ends.find({g, g}); it != curve_of_ends.end()) curve_patches[it->second].push_back(q);
      }
    for (std::size_t c = 0; c < n_curves; ++c)
      for (const std::size_t q : curve_patches[c])
        lambda[q] += static_cast<double>(points.curve_begin[c + 1] - points.curve_begin[c]);
  }
  // lambda_p = smoothing * N_p * h_u^2 h_v^2 (h = 1 / (n - degree), the knot spacings): the fairness
  // term's diagonal is then about `smoothing` times the data term's whatever the counts, the point
  // count or the scale.
  for (std::size_t q = 0; q < n_patches; ++q) {
    const double hu = 1.0 / (map.n_u(q) - p), hv = 1.0 / (map.n_v(q) - p);
    if (min_weight_points > 0) lambda[q] = std::max(lambda[q], min_weight_points * map.n_u(q) * map.n_v(q));
    lambda[q] *= smoothing * hu * hu * hv * hv;
  }
  return lambda;
}

}  // namespace

PatchFitter::PatchFitter(ControlPointMap map, const FitPoints& points, double smoothing, FixedUnknowns fixed,
                         std::vector<QuadraticTerm> penalties, double min_weight_points)
    : map_(std::move(map)), band_(2 * map_.degree + 1), fixed_(std::move(fixed)), penalties_(std::move(penalties)) {
  lambda_ = patch_fairness_weights(map_, points, smoothing, min_weight_points);
  // Per size, the thin-plate band of one patch in the data term's half band (see solve); the bases.
  std::map<std::array<int, 2>, std::uint32_t> shape_index;
  shape_of_.resize(map_.patch.size());
  for (std::size_t q = 0; q < map_.patch.size(); ++q) {
    auto [it, inserted] = shape_index.try_emplace(map_.size[q], static_cast<std::uint32_t>(shapes_.size()));
    if (inserted) {
      Shape sh;
      sh.n_u = map_.n_u(q);
      sh.n_v = map_.n_v(q);
      sh.fairness = detail::thin_plate_band(map_.degree, sh.n_u, sh.n_v);
      shapes_.push_back(std::move(sh));
    }
    shape_of_[q] = it->second;
  }
  auto add_basis = [&](int n) { bases_.try_emplace(n, map_.degree, n, 0); };
  for (const Shape& sh : shapes_) add_basis(sh.n_u), add_basis(sh.n_v);
  for (const auto& cps : map_.curve)
    if (!cps.empty()) add_basis(static_cast<int>(cps.size()));
  choose_condensation();
  check_fixed_unknowns();
  build_pattern();
}

void PatchFitter::check_fixed_unknowns() {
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
}

void PatchFitter::choose_condensation() {
  const int rows = map_.boundary_rows;
  const std::size_t n_patches = map_.patch.size();
  // Static condensation: each patch's interior unknowns (numbered last, (n_u - 2 rows)(n_v - 2 rows)
  // per patch in local order) couple only to that patch, so they are eliminated per patch with a
  // dense Cholesky factorization and only the boundary unknowns (corners, curves and, with two
  // boundary rows, the rows next to the sides) form the sparse system.
  auto interior_size = [&](const Shape& sh) { return std::max(sh.n_u - 2 * rows, 0) * std::max(sh.n_v - 2 * rows, 0); };
  condensed_ = n_patches > 0;
  std::size_t interiors = 0;
  for (std::size_t q = 0; q < n_patches; ++q) {
    const int m_interior = interior_size(shape(q));
    condensed_ = condensed_ && m_interior > 0 && m_interior <= max_condensed_interior;
    interiors += static_cast<std::size_t>(m_interior);
  }
  n_boundary_ = map_.n_unknowns - interiors;
  for (Shape& sh : shapes_) {
    for (int a = 0; a < sh.n_u * sh.n_v; ++a) {
      const int i = a / sh.n_v, j = a % sh.n_v;
      const bool boundary = std::min({i, j, sh.n_u - 1 - i, sh.n_v - 1 - j}) < rows;
      (boundary ? sh.boundary_local : sh.interior_local).push_back(a);
    }
  }
  std::size_t next_interior = n_boundary_;
  for (std::size_t q = 0; q < n_patches && condensed_; ++q) {
    const Shape& sh = shape(q);
    for (const int a : sh.interior_local)  // in local order, patch after patch
      if (static_cast<std::size_t>(map_.patch[q][static_cast<std::size_t>(a)]) != next_interior++) condensed_ = false;
  }
  for (std::size_t q = 0; q < n_patches && condensed_; ++q) {  // one unknown per local boundary control point
    std::vector<std::int32_t> ids;
    for (const int a : shape(q).boundary_local) ids.push_back(map_.patch[q][static_cast<std::size_t>(a)]);
    std::sort(ids.begin(), ids.end());
    condensed_ = std::adjacent_find(ids.begin(), ids.end()) == ids.end();
  }
}

void PatchFitter::build_pattern() {
  const int p = map_.degree;
  const std::size_t n_patches = map_.patch.size(), n_curves = map_.curve.size();
  // Sparsity pattern (lower triangle) and the slots of every local band entry.
  std::vector<Eigen::Triplet<double, std::int32_t>> triplets;
  auto add_pair = [&](std::int32_t r, std::int32_t c) {
    if (r >= c) triplets.emplace_back(r, c, 0.0);
  };
  if (condensed_) {
    for (std::size_t q = 0; q < n_patches; ++q)
      for (const int a : shape(q).boundary_local)
        for (const int b2 : shape(q).boundary_local)
          add_pair(map_.patch[q][static_cast<std::size_t>(a)], map_.patch[q][static_cast<std::size_t>(b2)]);
  }
  for (std::size_t q = 0; q < n_patches && !condensed_; ++q) {
    const int n_u = map_.n_u(q), n_v = map_.n_v(q);
    for (int i = 0; i < n_u; ++i)
      for (int j = 0; j < n_v; ++j)
        for (int di = -p; di <= p; ++di)
          for (int dj = -p; dj <= p; ++dj) {
            const int k = i + di, l = j + dj;
            if (k < 0 || k >= n_u || l < 0 || l >= n_v) continue;
            add_pair(map_.patch[q][static_cast<std::size_t>(i * n_v + j)], map_.patch[q][static_cast<std::size_t>(k * n_v + l)]);
          }
  }
  for (std::size_t c = 0; c < n_curves; ++c) {
    const int n = static_cast<int>(map_.curve[c].size());
    for (int i = 0; i < n; ++i)
      for (int d = -p; d <= p; ++d) {
        const int k = i + d;
        if (k < 0 || k >= n) continue;
        add_pair(map_.curve[c][static_cast<std::size_t>(i)], map_.curve[c][static_cast<std::size_t>(k)]);
      }
  }
  for (const QuadraticTerm& t : penalties_)
    for (const std::int32_t r : t.unknowns)
      for (const std::int32_t c : t.unknowns) {
        MESHFIT_ENSURE(!condensed_ || (static_cast<std::size_t>(r) < n_boundary_ && static_cast<std::size_t>(c) < n_boundary_),
                       "a penalty term couples an unknown that is condensed");
        add_pair(r, c);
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
    patch_slots_.resize(n_patches);
    for (std::size_t q = 0; q < n_patches; ++q) {
      const std::vector<int>& boundary = shape(q).boundary_local;
      const std::size_t nbl = boundary.size();
      auto& slots = patch_slots_[q];  // lower triangle of the local boundary block: (a, b), b <= a, at a * nbl + b
      slots.assign(nbl * nbl, -1);
      for (std::size_t a = 0; a < nbl; ++a)
        for (std::size_t b2 = 0; b2 <= a; ++b2)
          slots[a * nbl + b2] = slot(map_.patch[q][static_cast<std::size_t>(boundary[a])], map_.patch[q][static_cast<std::size_t>(boundary[b2])]);
    }
  }
  patch_slots_.resize(n_patches);
  patch_twice_.resize(n_patches);
  for (std::size_t q = 0; q < n_patches && !condensed_; ++q) {
    auto& slots = patch_slots_[q];
    slots.assign(shape(q).band_size(half), -1);
    for_each_half_band_pair(map_.n_u(q), map_.n_v(q), p, [&](int a, int c, std::size_t e) {
      const std::int32_t g = map_.patch[q][static_cast<std::size_t>(a)], other = map_.patch[q][static_cast<std::size_t>(c)];
      slots[e] = slot(g, other);
      if (g == other && a != c) patch_twice_[q].push_back(static_cast<std::int32_t>(e));
    });
  }
  // The penalty terms' entries, summed per slot (in slot order) once: they do not depend on the parameters.
  {
    std::map<std::int32_t, double> sums;
    for (const QuadraticTerm& t : penalties_) {
      const std::size_t m = t.unknowns.size();
      for (std::size_t a = 0; a < m; ++a)
        for (std::size_t b2 = 0; b2 < m; ++b2)
          if (t.unknowns[a] >= t.unknowns[b2] && t.matrix[a * m + b2] != 0) sums[slot(t.unknowns[a], t.unknowns[b2])] += t.matrix[a * m + b2];
    }
    penalty_entries_.assign(sums.begin(), sums.end());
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
    const int n = static_cast<int>(map_.curve[c].size());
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
  assemble_local_systems(points);
  throw_if_cancelled(cancel_);
  return condensed_ ? solve_condensed(t0) : solve_full(t0);
}

void PatchFitter::assemble_local_systems(const FitPoints& points) {
  const int p1 = map_.degree + 1, half = half_band();
  const std::size_t n_patches = map_.patch.size(), n_curves = map_.curve.size();
  // One assembly per patch size and per curve count.
  std::deque<detail::LocalAssembly> shape_assembly;
  for (const Shape& sh : shapes_) shape_assembly.emplace_back(basis(sh.n_u), basis(sh.n_v));
  std::map<int, detail::LocalAssembly> curve_assembly;
  for (const auto& [n, b] : bases_) curve_assembly.try_emplace(n, b, b);
  // Per patch, in parallel; a patch with many points is summed over fixed chunks of points (the
  // same chunks for any thread count) in chunk order, so results do not depend on the threads.
  patch_a_.resize(n_patches);
  patch_r_.resize(n_patches);
  curve_a_.resize(n_curves);
  curve_r_.resize(n_curves);
  tbb::parallel_for(std::size_t{0}, n_patches, [&](std::size_t q) {
    if (cancel_requested(cancel_)) return;  // solve throws once the assembly returns
    const Shape& sh = shape(q);
    const detail::LocalAssembly& local = shape_assembly[shape_of_[q]];
    auto accumulate_patch = [&](std::size_t begin, std::size_t end, double* a, Vec3* r) { local.add_patch_points(points, begin, end, a, r); };
    const std::size_t patch_band = sh.band_size(half), nn = static_cast<std::size_t>(sh.n_u * sh.n_v);
    auto& a = patch_a_[q];
    auto& r = patch_r_[q];
    a.assign(patch_band, 0.0);
    r.assign(nn, Vec3::Zero());
    const std::size_t begin = points.patch_begin[q], end = points.patch_begin[q + 1];
    const std::size_t n_chunks = (end - begin + chunk_points - 1) / chunk_points;
    if (n_chunks <= 1) {
      accumulate_patch(begin, end, a.data(), r.data());
    } else {
      std::vector<std::vector<double>> chunk_a(n_chunks);
      std::vector<std::vector<Vec3>> chunk_r(n_chunks);
      tbb::parallel_for(std::size_t{0}, n_chunks, [&](std::size_t c) {
        chunk_a[c].assign(patch_band, 0.0);
        chunk_r[c].assign(nn, Vec3::Zero());
        accumulate_patch(begin + c * chunk_points, std::min(end, begin + (c + 1) * chunk_points), chunk_a[c].data(), chunk_r[c].data());
      });
      for (std::size_t c = 0; c < n_chunks; ++c) {
        for (std::size_t e = 0; e < patch_band; ++e) a[e] += chunk_a[c][e];
        for (std::size_t e = 0; e < r.size(); ++e) r[e] += chunk_r[c][e];
      }
    }
    const double lambda = lambda_[q];
    if (lambda != 0)
      for (std::size_t e = 0; e < patch_band; ++e) a[e] += lambda * sh.fairness[e];
  });
  tbb::parallel_for(std::size_t{0}, n_curves, [&](std::size_t c) {
    if (map_.curve[c].empty()) return;
    const std::size_t n = map_.curve[c].size();
    auto& a = curve_a_[c];
    auto& r = curve_r_[c];
    a.assign(n * static_cast<std::size_t>(p1), 0.0);
    r.assign(n, Vec3::Zero());
    curve_assembly.at(static_cast<int>(n)).add_curve_points(points, c, a.data(), r.data());
  });
}

std::vector<Vec3> PatchFitter::solve_full(std::chrono::steady_clock::time_point t0) {
  const std::size_t n_patches = map_.patch.size();
  // Sum into the global system in a fixed order.
  double* values = matrix_.valuePtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(static_cast<Eigen::Index>(map_.n_unknowns), 3);
  for (std::size_t q = 0; q < n_patches; ++q) {
    const auto& slots = patch_slots_[q];
    const auto& a = patch_a_[q];
    for (std::size_t e = 0; e < a.size(); ++e)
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
  m << "fit: the normal matrix (" << map_.n_unknowns << " unknowns, ";
  if (const int n = map_.uniform_count(); n > 0) m << n << "x" << n << " control points per patch";
  else m << "up to " << map_.max_count() << " control points per patch side";
  m << ") is not positive definite: too few points for the control points; use fewer control points or a positive smoothing";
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
  for (const auto& [slot, value] : penalty_entries_) values[slot] += value;
  for (std::size_t c = 0; c < map_.curve.size(); ++c) {
    if (map_.curve[c].empty()) continue;
    const auto& slots = curve_slots_[c];
    for (std::size_t e = 0; e < slots.size(); ++e)
      if (slots[e] >= 0) values[slots[e]] += curve_a_[c][e];
    for (const std::int32_t e : curve_twice_[c]) values[slots[static_cast<std::size_t>(e)]] += curve_a_[c][static_cast<std::size_t>(e)];
    for (std::size_t k = 0; k < curve_r_[c].size(); ++k) rhs.row(map_.curve[c][k]) += curve_r_[c][k].transpose();
  }
}

Eigen::MatrixX3d PatchFitter::factorize_and_solve(const Eigen::MatrixX3d& rhs) {
  if (!cholesky_.analyzed()) cholesky_.analyze(matrix_);
  throw_if_cancelled(cancel_);
  try {
    cholesky_.factorize(matrix_);
  } catch (const SolverError&) {
    throw_if_cancelled(cancel_);  // a factorization stopped by the flag is no verdict on the matrix
    throw not_positive_definite();
  }
  return cholesky_.solve(rhs);
}

std::vector<Vec3> PatchFitter::solve_condensed(std::chrono::steady_clock::time_point t0) {
  const int p = map_.degree;
  const std::size_t n_patches = map_.patch.size();
  // Per patch: the dense local system from the half band, interior unknowns first, its interior
  // eliminated: D_II = L L^T, X = L^-1 D_IB, y = L^-1 r_I, Schur complement D_BB - X^T X (lower
  // triangle), reduced right-hand side r_B - X^T y. `order` per size: a local index's row there.
  std::vector<std::vector<Eigen::Index>> order(shapes_.size());
  for (std::size_t k = 0; k < shapes_.size(); ++k) {
    const Shape& sh = shapes_[k];
    const auto ni = static_cast<Eigen::Index>(sh.interior_local.size());
    order[k].resize(static_cast<std::size_t>(sh.n_u * sh.n_v));
    for (Eigen::Index i = 0; i < ni; ++i) order[k][static_cast<std::size_t>(sh.interior_local[static_cast<std::size_t>(i)])] = i;
    for (std::size_t i = 0; i < sh.boundary_local.size(); ++i) order[k][static_cast<std::size_t>(sh.boundary_local[i])] = ni + static_cast<Eigen::Index>(i);
  }
  condensed_l_.resize(n_patches);
  condensed_x_.resize(n_patches);
  condensed_y_.resize(n_patches);
  std::vector<Eigen::MatrixXd> schur(n_patches);
  std::vector<Eigen::MatrixX3d> reduced_rhs(n_patches);
  std::vector<char> failed(n_patches, 0);
  tbb::parallel_for(std::size_t{0}, n_patches, [&](std::size_t q) {
    if (cancel_requested(cancel_)) return;
    const Shape& sh = shape(q);
    const std::vector<Eigen::Index>& at = order[shape_of_[q]];
    const auto nn = static_cast<Eigen::Index>(sh.n_u * sh.n_v);
    const auto nbl = static_cast<Eigen::Index>(sh.boundary_local.size()), ni = static_cast<Eigen::Index>(sh.interior_local.size());
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(nn, nn);
    const auto& a = patch_a_[q];
    for_each_half_band_pair(sh.n_u, sh.n_v, p, [&](int x, int y, std::size_t e) {
      d(at[static_cast<std::size_t>(x)], at[static_cast<std::size_t>(y)]) = d(at[static_cast<std::size_t>(y)], at[static_cast<std::size_t>(x)]) = a[e];
    });
    Eigen::MatrixX3d r(nn, 3);
    for (Eigen::Index k = 0; k < nn; ++k) r.row(at[static_cast<std::size_t>(k)]) = patch_r_[q][static_cast<std::size_t>(k)].transpose();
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
  throw_if_cancelled(cancel_);
  if (std::find(failed.begin(), failed.end(), 1) != failed.end()) throw not_positive_definite();
  // The boundary system, summed in a fixed order.
  double* values = matrix_.valuePtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(static_cast<Eigen::Index>(n_boundary_), 3);
  for (std::size_t q = 0; q < n_patches; ++q) {
    const auto& slots = patch_slots_[q];
    const std::vector<int>& boundary = shape(q).boundary_local;
    const auto nbl = static_cast<Eigen::Index>(boundary.size());
    for (Eigen::Index a = 0; a < nbl; ++a) {
      for (Eigen::Index c = 0; c <= a; ++c) values[slots[static_cast<std::size_t>(a * nbl + c)]] += schur[q](a, c);
      rhs.row(map_.patch[q][static_cast<std::size_t>(boundary[static_cast<std::size_t>(a)])]) += reduced_rhs[q].row(a);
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
    const Shape& sh = shape(q);
    const auto nbl = static_cast<Eigen::Index>(sh.boundary_local.size()), ni = static_cast<Eigen::Index>(sh.interior_local.size());
    Eigen::MatrixX3d local_b(nbl, 3);
    for (Eigen::Index a = 0; a < nbl; ++a)
      local_b.row(a) = xb.row(map_.patch[q][static_cast<std::size_t>(sh.boundary_local[static_cast<std::size_t>(a)])]);
    Eigen::MatrixX3d xi = condensed_y_[q] - condensed_x_[q] * local_b;
    condensed_l_[q].triangularView<Eigen::Lower>().transpose().solveInPlace(xi);
    for (Eigen::Index k = 0; k < ni; ++k)
      result[static_cast<std::size_t>(map_.patch[q][static_cast<std::size_t>(sh.interior_local[static_cast<std::size_t>(k)])])] = xi.row(k).transpose();
  });
  solve_seconds_ = seconds_since(t1);
  for (const Vec3& x : result)
    if (!x.allFinite()) throw SolverError("fit: the least-squares solution is not finite");
  return result;
}

}  // namespace meshfit
