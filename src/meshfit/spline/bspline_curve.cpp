#include "meshfit/spline/bspline_curve.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"
#include "meshfit/spline/basis.h"
#include "meshfit/spline/knot_vector.h"

namespace meshfit {
namespace {

constexpr int buffer_size = max_spline_degree + 1;

}  // namespace

BSplineCurve::BSplineCurve(int degree, std::vector<double> knots, std::vector<Vec3> control_points)
    : degree_(degree), knots_(std::move(knots)), control_points_(std::move(control_points)) {
  validate_knot_vector(knots_, degree_, static_cast<int>(control_points_.size()));
  if (!is_clamped(knots_, degree_))
    throw InvalidInputError("B-spline curve knot vector is not clamped: the first and the last degree + 1 knots must be equal");
  for (std::size_t i = 0; i < control_points_.size(); ++i) {
    if (!control_points_[i].allFinite()) {
      std::ostringstream s;
      s << "B-spline curve control point " << i << " is not finite";
      throw InvalidInputError(s.str());
    }
  }
}

BSplineCurve BSplineCurve::clamped_uniform(int degree, std::vector<Vec3> control_points) {
  std::vector<double> knots = clamped_uniform_knots(degree, static_cast<int>(control_points.size()));
  return BSplineCurve(degree, std::move(knots), std::move(control_points));
}

Vec3 BSplineCurve::evaluate(double u) const {
  u = std::clamp(u, u_min(), u_max());
  const int span = find_span(knots_, degree_, u);
  std::array<double, buffer_size> n;
  basis_functions(knots_, degree_, span, u, n);
  const Vec3* cp = control_points_.data() + (span - degree_);
  Vec3 point = Vec3::Zero();
  for (int j = 0; j <= degree_; ++j) point += n[j] * cp[j];
  return point;
}

void BSplineCurve::evaluate_derivatives(double u, int order, std::span<Vec3> derivatives) const {
  MESHFIT_ASSERT(order >= 0 && static_cast<int>(derivatives.size()) >= order + 1, "derivative buffer too small");
  u = std::clamp(u, u_min(), u_max());
  const int p = degree_;
  const int top = std::min(order, p);
  const int span = find_span(knots_, p, u);
  std::array<double, buffer_size * buffer_size> d;
  basis_derivatives(knots_, p, span, u, top, d);
  const Vec3* cp = control_points_.data() + (span - p);
  for (int k = 0; k <= top; ++k) {
    Vec3 sum = Vec3::Zero();
    for (int j = 0; j <= p; ++j) sum += d[k * (p + 1) + j] * cp[j];
    derivatives[k] = sum;
  }
  for (int k = top + 1; k <= order; ++k) derivatives[k] = Vec3::Zero();
}

namespace {

// Rounding error of |p - q|^2: steps that change it by less cannot be judged by its value, and
// are accepted (near the minimum the Newton step is then exact to rounding).
double rounding_noise(double f, const Vec3& q, const Vec3& p) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  return 8.0 * eps * (f + std::sqrt(f) * std::max(q.lpNorm<Eigen::Infinity>(), p.lpNorm<Eigen::Infinity>()));
}

struct CurveState {
  double u;
  Vec3 point;
  double f;  // |C(u) - q|^2
};

CurveClosestPoint finish(const CurveState& s) { return {s.u, s.point, std::sqrt(s.f)}; }

CurveState newton(const BSplineCurve& curve, const Vec3& q, double u, const ClosestPointOptions& options) {
  const double lo = curve.u_min();
  const double hi = curve.u_max();
  const double tol = options.parameter_tolerance * (hi - lo);
  u = std::clamp(u, lo, hi);
  std::array<Vec3, 3> d;
  CurveState s{u, curve.evaluate(u), 0.0};
  s.f = (s.point - q).squaredNorm();
  for (int it = 0; it < options.max_iterations; ++it) {
    curve.evaluate_derivatives(s.u, 2, d);
    const Vec3 r = d[0] - q;
    const double g = d[1].dot(r);  // half the derivative of f
    const double gn = d[1].squaredNorm();
    const double h = gn + d[2].dot(r);
    // At a bound with the gradient pointing out of the domain: a constrained minimum.
    if (g == 0.0 || (s.u <= lo && g > 0.0) || (s.u >= hi && g < 0.0)) break;
    double step;
    if (h > 0.0) step = -g / h;
    else if (gn > 0.0) step = -g / gn;  // Gauss-Newton: a descent direction
    else break;                         // C'(u) = 0 and no curvature towards q
    bool moved = false;
    double t = 1.0;
    for (int halving = 0; halving < 60; ++halving, t *= 0.5) {
      const double un = std::clamp(s.u + t * step, lo, hi);
      if (std::abs(un - s.u) <= tol) break;
      const Vec3 pn = curve.evaluate(un);
      const double fn = (pn - q).squaredNorm();
      if (fn <= s.f + rounding_noise(s.f, q, pn)) {
        moved = std::abs(un - s.u) > tol;
        s = {un, pn, fn};
        break;
      }
    }
    if (!moved) break;
  }
  return s;
}

}  // namespace

CurveClosestPoint refine_closest_point(const BSplineCurve& curve, const Vec3& query, double u_start,
                                       const ClosestPointOptions& options) {
  return finish(newton(curve, query, u_start, options));
}

CurveClosestPoint closest_point(const BSplineCurve& curve, const Vec3& query, const ClosestPointOptions& options) {
  // Samples at samples_per_span points per non-empty knot span, end points included.
  const std::vector<double>& knots = curve.knots();
  const int per_span = std::max(1, options.samples_per_span);
  std::vector<double> us;
  for (std::size_t i = static_cast<std::size_t>(curve.degree()); i < static_cast<std::size_t>(curve.n_control_points()); ++i) {
    if (!(knots[i] < knots[i + 1])) continue;
    for (int k = 0; k < per_span; ++k) us.push_back(knots[i] + (knots[i + 1] - knots[i]) * k / per_span);
  }
  us.push_back(curve.u_max());
  std::vector<double> f(us.size());
  for (std::size_t i = 0; i < us.size(); ++i) f[i] = (curve.evaluate(us[i]) - query).squaredNorm();
  // Local minima of the samples, nearest first.
  std::vector<std::size_t> minima;
  for (std::size_t i = 0; i < us.size(); ++i) {
    const bool left_ok = i == 0 || f[i] <= f[i - 1];
    const bool right_ok = i + 1 == us.size() || f[i] < f[i + 1];
    if (left_ok && right_ok) minima.push_back(i);
  }
  if (minima.empty()) minima.push_back(static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin()));
  std::sort(minima.begin(), minima.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
  const std::size_t n_candidates = std::min(minima.size(), static_cast<std::size_t>(std::max(1, options.candidates)));
  CurveState best = newton(curve, query, us[minima[0]], options);
  for (std::size_t c = 1; c < n_candidates; ++c) {
    const CurveState s = newton(curve, query, us[minima[c]], options);
    if (s.f < best.f) best = s;
  }
  return finish(best);
}

}  // namespace meshfit
