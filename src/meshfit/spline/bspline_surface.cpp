#include "meshfit/spline/bspline_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"
#include "meshfit/spline/basis.h"
#include "meshfit/spline/knot_vector.h"
#include "meshfit/spline/surface_newton.h"

namespace meshfit {
namespace {

constexpr int buffer_size = max_spline_degree + 1;

void check_direction(const std::vector<double>& knots, int degree, int n, const char* direction) {
  try {
    validate_knot_vector(knots, degree, n);
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(std::string("B-spline surface, ") + direction + " direction: " + e.what());
  }
  if (!is_clamped(knots, degree))
    throw InvalidInputError(std::string("B-spline surface, ") + direction +
                            " direction: knot vector is not clamped: the first and the last degree + 1 knots must be equal");
}

int count_from_knots(const std::vector<double>& knots, int degree) {
  return static_cast<int>(knots.size()) - degree - 1;
}

}  // namespace

BSplineSurface::BSplineSurface(int degree_u, int degree_v, std::vector<double> knots_u, std::vector<double> knots_v,
                               std::vector<Vec3> control_points)
    : degree_u_(degree_u),
      degree_v_(degree_v),
      knots_u_(std::move(knots_u)),
      knots_v_(std::move(knots_v)),
      n_u_(count_from_knots(knots_u_, degree_u)),
      n_v_(count_from_knots(knots_v_, degree_v)),
      control_points_(std::move(control_points)) {
  check_direction(knots_u_, degree_u_, n_u_, "u");
  check_direction(knots_v_, degree_v_, n_v_, "v");
  const std::size_t expected = static_cast<std::size_t>(n_u_) * static_cast<std::size_t>(n_v_);
  if (control_points_.size() != expected) {
    std::ostringstream s;
    s << "B-spline surface has " << control_points_.size() << " control points; its knot vectors need n_u * n_v = "
      << n_u_ << " * " << n_v_ << " = " << expected;
    throw InvalidInputError(s.str());
  }
  for (std::size_t k = 0; k < control_points_.size(); ++k) {
    if (!control_points_[k].allFinite()) {
      std::ostringstream s;
      s << "B-spline surface control point (" << k / static_cast<std::size_t>(n_v_) << ", "
        << k % static_cast<std::size_t>(n_v_) << ") is not finite";
      throw InvalidInputError(s.str());
    }
  }
}

BSplineSurface BSplineSurface::clamped_uniform(int degree, int n_u, int n_v, std::vector<Vec3> control_points) {
  return BSplineSurface(degree, degree, clamped_uniform_knots(degree, n_u), clamped_uniform_knots(degree, n_v),
                        std::move(control_points));
}

Vec3 BSplineSurface::evaluate(double u, double v) const {
  u = std::clamp(u, u_min(), u_max());
  v = std::clamp(v, v_min(), v_max());
  const int pu = degree_u_;
  const int pv = degree_v_;
  const int span_u = find_span(knots_u_, pu, u);
  const int span_v = find_span(knots_v_, pv, v);
  std::array<double, buffer_size> nu;
  std::array<double, buffer_size> nv;
  basis_functions(knots_u_, pu, span_u, u, nu);
  basis_functions(knots_v_, pv, span_v, v, nv);
  // Sum along u first, then along v, as evaluate_derivatives does (so both give bitwise the same
  // point). On a boundary the unit basis makes this the boundary curve's own sum, term by term.
  Vec3 point = Vec3::Zero();
  for (int s = 0; s <= pv; ++s) {
    Vec3 temp = Vec3::Zero();
    for (int r = 0; r <= pu; ++r) temp += nu[r] * control_points_[index(span_u - pu + r, span_v - pv + s)];
    point += nv[s] * temp;
  }
  return point;
}

void BSplineSurface::evaluate_derivatives(double u, double v, int order, std::span<Vec3> derivatives) const {
  MESHFIT_ASSERT(order >= 0 && static_cast<int>(derivatives.size()) >= (order + 1) * (order + 1),
                 "derivative buffer too small");
  u = std::clamp(u, u_min(), u_max());
  v = std::clamp(v, v_min(), v_max());
  const int pu = degree_u_;
  const int pv = degree_v_;
  const int top_u = std::min(order, pu);
  const int top_v = std::min(order, pv);
  const int span_u = find_span(knots_u_, pu, u);
  const int span_v = find_span(knots_v_, pv, v);
  std::array<double, buffer_size * buffer_size> du;
  std::array<double, buffer_size * buffer_size> dv;
  basis_derivatives(knots_u_, pu, span_u, u, top_u, du);
  basis_derivatives(knots_v_, pv, span_v, v, top_v, dv);
  const int stride = order + 1;
  for (int k = 0; k < stride * stride; ++k) derivatives[k] = Vec3::Zero();
  std::array<Vec3, buffer_size> temp;
  for (int k = 0; k <= top_u; ++k) {
    for (int s = 0; s <= pv; ++s) {
      Vec3 sum = Vec3::Zero();
      for (int r = 0; r <= pu; ++r) sum += du[k * (pu + 1) + r] * control_points_[index(span_u - pu + r, span_v - pv + s)];
      temp[s] = sum;
    }
    const int top_l = std::min(order - k, top_v);
    for (int l = 0; l <= top_l; ++l) {
      Vec3 sum = Vec3::Zero();
      for (int s = 0; s <= pv; ++s) sum += dv[l * (pv + 1) + s] * temp[s];
      derivatives[k * stride + l] = sum;
    }
  }
}

SurfaceDerivatives BSplineSurface::evaluate_derivatives(double u, double v) const {
  std::array<Vec3, 9> d;
  evaluate_derivatives(u, v, 2, d);
  return {d[0], d[3], d[1], d[6], d[4], d[2]};
}

Vec3 BSplineSurface::normal(double u, double v) const {
  u = std::clamp(u, u_min(), u_max());
  v = std::clamp(v, v_min(), v_max());
  std::array<Vec3, 4> d;
  evaluate_derivatives(u, v, 1, d);
  Vec3 n = d[2].cross(d[1]);  // S_u x S_v
  if (n.norm() > 1e-12 * d[2].norm() * d[1].norm()) return n.normalized();
  // Degenerate point: step a little towards the middle of the domain.
  const double shift = 1e-6;
  const double um = u + shift * (0.5 * (u_min() + u_max()) - u);
  const double vm = v + shift * (0.5 * (v_min() + v_max()) - v);
  evaluate_derivatives(um, vm, 1, d);
  n = d[2].cross(d[1]);
  return n.norm() > 0.0 ? Vec3(n.normalized()) : Vec3(Vec3::Zero());
}

BSplineCurve BSplineSurface::boundary_curve(SurfaceBoundary side) const {
  std::vector<Vec3> points;
  switch (side) {
    case SurfaceBoundary::u_min:
    case SurfaceBoundary::u_max: {
      const int i = side == SurfaceBoundary::u_min ? 0 : n_u_ - 1;
      points.assign(control_points_.begin() + static_cast<std::ptrdiff_t>(index(i, 0)),
                    control_points_.begin() + static_cast<std::ptrdiff_t>(index(i, 0) + static_cast<std::size_t>(n_v_)));
      return BSplineCurve(degree_v_, knots_v_, std::move(points));
    }
    case SurfaceBoundary::v_min:
    case SurfaceBoundary::v_max: {
      const int j = side == SurfaceBoundary::v_min ? 0 : n_v_ - 1;
      points.reserve(static_cast<std::size_t>(n_u_));
      for (int i = 0; i < n_u_; ++i) points.push_back(control_point(i, j));
      return BSplineCurve(degree_u_, knots_u_, std::move(points));
    }
  }
  throw InternalError("unknown surface boundary");
}

BSplineCurve BSplineSurface::iso_curve_u(double u) const {
  if (u <= u_min()) return boundary_curve(SurfaceBoundary::u_min);
  if (u >= u_max()) return boundary_curve(SurfaceBoundary::u_max);
  const int pu = degree_u_;
  const int span = find_span(knots_u_, pu, u);
  std::array<double, buffer_size> nu;
  basis_functions(knots_u_, pu, span, u, nu);
  std::vector<Vec3> points(static_cast<std::size_t>(n_v_), Vec3::Zero());
  for (int j = 0; j < n_v_; ++j)
    for (int r = 0; r <= pu; ++r) points[static_cast<std::size_t>(j)] += nu[r] * control_point(span - pu + r, j);
  return BSplineCurve(degree_v_, knots_v_, std::move(points));
}

BSplineCurve BSplineSurface::iso_curve_v(double v) const {
  if (v <= v_min()) return boundary_curve(SurfaceBoundary::v_min);
  if (v >= v_max()) return boundary_curve(SurfaceBoundary::v_max);
  const int pv = degree_v_;
  const int span = find_span(knots_v_, pv, v);
  std::array<double, buffer_size> nv;
  basis_functions(knots_v_, pv, span, v, nv);
  std::vector<Vec3> points(static_cast<std::size_t>(n_u_), Vec3::Zero());
  for (int i = 0; i < n_u_; ++i)
    for (int s = 0; s <= pv; ++s) points[static_cast<std::size_t>(i)] += nv[s] * control_point(i, span - pv + s);
  return BSplineCurve(degree_u_, knots_u_, std::move(points));
}

// ---------------------------------------------------------------------------------------------
// Closest point

namespace {

// Samples at per_span points per non-empty knot span, end point included.
std::vector<double> sample_parameters(const std::vector<double>& knots, int degree, int n, int per_span) {
  std::vector<double> t;
  for (int i = degree; i < n; ++i) {
    const double a = knots[static_cast<std::size_t>(i)];
    const double b = knots[static_cast<std::size_t>(i) + 1];
    if (!(a < b)) continue;
    for (int k = 0; k < per_span; ++k) t.push_back(a + (b - a) * k / per_span);
  }
  t.push_back(knots[static_cast<std::size_t>(n)]);
  return t;
}

}  // namespace

SurfaceClosestPoint refine_closest_point(const BSplineSurface& surface, const Vec3& query, double u_start,
                                         double v_start, const ClosestPointOptions& options) {
  return detail::surface_newton(surface, query, u_start, v_start, options);
}

SurfaceProjector::SurfaceProjector(const BSplineSurface& surface, const ClosestPointOptions& options)
    : surface_(&surface), options_(options) {
  const int per_span = std::max(1, options.samples_per_span);
  us_ = sample_parameters(surface.knots_u(), surface.degree_u(), surface.n_u(), per_span);
  vs_ = sample_parameters(surface.knots_v(), surface.degree_v(), surface.n_v(), per_span);
  samples_.reserve(us_.size() * vs_.size());
  for (double u : us_)
    for (double v : vs_) samples_.push_back(surface.evaluate(u, v));
}

SurfaceClosestPoint SurfaceProjector::closest_point(const Vec3& query) const {
  const std::size_t n_a = us_.size();
  const std::size_t n_b = vs_.size();
  // Squared distances to the samples, in a per-thread buffer (no allocation after the first query).
  thread_local std::vector<double> f;
  f.resize(samples_.size());
  for (std::size_t k = 0; k < samples_.size(); ++k) f[k] = (samples_[k] - query).squaredNorm();

  // The best `candidates` local minima of the sample grid (8-neighbourhood), nearest first.
  constexpr std::size_t max_candidates = 8;
  const std::size_t n_candidates =
      std::clamp(static_cast<std::size_t>(std::max(1, options_.candidates)), std::size_t{1}, max_candidates);
  std::array<std::size_t, max_candidates> best;
  std::size_t n_best = 0;
  for (std::size_t a = 0; a < n_a; ++a) {
    for (std::size_t b = 0; b < n_b; ++b) {
      const std::size_t k = a * n_b + b;
      const double fk = f[k];
      if (n_best == n_candidates && fk >= f[best[n_best - 1]]) continue;
      bool minimum = true;
      for (std::size_t a2 = a == 0 ? 0 : a - 1; minimum && a2 <= std::min(a + 1, n_a - 1); ++a2)
        for (std::size_t b2 = b == 0 ? 0 : b - 1; b2 <= std::min(b + 1, n_b - 1); ++b2) {
          const std::size_t k2 = a2 * n_b + b2;
          // Ties go to the first sample so a plateau gives one candidate.
          if (f[k2] < fk || (f[k2] == fk && k2 < k)) {
            minimum = false;
            break;
          }
        }
      if (!minimum) continue;
      std::size_t pos = std::min(n_best, n_candidates - 1);
      while (pos > 0 && f[best[pos - 1]] > fk) {
        best[pos] = best[pos - 1];
        --pos;
      }
      best[pos] = k;
      n_best = std::min(n_best + 1, n_candidates);
    }
  }
  MESHFIT_ENSURE(n_best > 0, "sample grid without a minimum");

  SurfaceClosestPoint result;
  for (std::size_t c = 0; c < n_best; ++c) {
    const std::size_t k = best[c];
    const SurfaceClosestPoint r = refine_closest_point(*surface_, query, us_[k / n_b], vs_[k % n_b], options_);
    if (c == 0 || r.distance < result.distance) result = r;
  }
  return result;
}

SurfaceClosestPoint closest_point(const BSplineSurface& surface, const Vec3& query, const ClosestPointOptions& options) {
  return SurfaceProjector(surface, options).closest_point(query);
}

}  // namespace meshfit
