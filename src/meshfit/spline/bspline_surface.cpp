#include "meshfit/spline/bspline_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"
#include "meshfit/spline/basis.h"
#include "meshfit/spline/knot_vector.h"
#include "meshfit/spline/surface_newton.h"
#include "meshfit/spline/uniform_basis.h"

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

// The Bezier segments of a clamped B-spline of degree p by knot insertion (Boehm): every distinct
// interior knot raised to multiplicity p. Segment s's control points are result[s p .. s p + p].
std::vector<Vec3> bezier_segments(std::vector<double> knots, int p, std::vector<Vec3> points) {
  const double first = knots[static_cast<std::size_t>(p)];
  const double last = knots[knots.size() - 1 - static_cast<std::size_t>(p)];
  std::size_t k = static_cast<std::size_t>(p) + 1;
  while (k < knots.size() && knots[k] < last) {
    const double t = knots[k];
    if (!(t > first)) {
      ++k;
      continue;
    }
    std::size_t multiplicity = 0;
    while (k + multiplicity < knots.size() && knots[k + multiplicity] == t) ++multiplicity;
    for (std::size_t m = multiplicity; m < static_cast<std::size_t>(p); ++m) {
      // Insert t once: the span is [knots[j], knots[j + 1]) with j the last index of t.
      const std::size_t j = k + m - 1;
      std::vector<Vec3> q(points.size() + 1);
      for (std::size_t i = 0; i < q.size(); ++i) {
        if (i + static_cast<std::size_t>(p) <= j) {
          q[i] = points[i];
        } else if (i > j) {
          q[i] = points[i - 1];
        } else {
          const double alpha = (t - knots[i]) / (knots[i + static_cast<std::size_t>(p)] - knots[i]);
          q[i] = (1 - alpha) * points[i - 1] + alpha * points[i];
        }
      }
      points = std::move(q);
      knots.insert(knots.begin() + static_cast<std::ptrdiff_t>(j) + 1, t);
    }
    k += static_cast<std::size_t>(p);
  }
  return points;
}

// The distinct knots of the domain, first to last.
std::vector<double> breakpoints(const std::vector<double>& knots, int degree, int n) {
  std::vector<double> b;
  for (int i = degree; i <= n; ++i) {
    const double t = knots[static_cast<std::size_t>(i)];
    if (b.empty() || t > b.back()) b.push_back(t);
  }
  return b;
}

// Splits a Bezier polygon (n + 1 points at stride) at its middle into left and right (n + 1 each).
void de_casteljau_halves(const Vec3* points, std::size_t stride, int n, Vec3* left, Vec3* right, std::size_t out_stride) {
  std::array<Vec3, max_spline_degree + 1> w;
  for (int i = 0; i <= n; ++i) w[static_cast<std::size_t>(i)] = points[static_cast<std::size_t>(i) * stride];
  left[0] = w[0];
  right[static_cast<std::size_t>(n) * out_stride] = w[static_cast<std::size_t>(n)];
  for (int r = 1; r <= n; ++r) {
    for (int i = 0; i <= n - r; ++i) w[static_cast<std::size_t>(i)] = 0.5 * (w[static_cast<std::size_t>(i)] + w[static_cast<std::size_t>(i) + 1]);
    left[static_cast<std::size_t>(r) * out_stride] = w[0];
    right[static_cast<std::size_t>(n - r) * out_stride] = w[static_cast<std::size_t>(n - r)];
  }
}

}  // namespace

SurfaceClosestPoint refine_closest_point(const BSplineSurface& surface, const Vec3& query, double u_start,
                                         double v_start, const ClosestPointOptions& options) {
  return detail::surface_newton(surface, query, u_start, v_start, options);
}

double SurfaceProjector::Box::squared_distance(const Vec3& x) const {
  double d2 = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double t = axis[k].dot(x);
    const double e = std::max({lo[k] - t, t - hi[k], 0.0});
    d2 += e * e;
  }
  return d2;
}

SurfaceProjector::Box SurfaceProjector::piece_box(const Vec3* points) const {
  const auto cols = static_cast<std::size_t>(pv_ + 1);
  const auto cp = [&](int i, int j) -> const Vec3& { return points[static_cast<std::size_t>(i) * cols + static_cast<std::size_t>(j)]; };
  const Vec3 along_u = cp(pu_, 0) + cp(pu_, pv_) - cp(0, 0) - cp(0, pv_);
  const Vec3 along_v = cp(0, pv_) + cp(pu_, pv_) - cp(0, 0) - cp(pu_, 0);
  Box box;
  box.axis = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  if (const Vec3 normal = along_u.cross(along_v); normal.norm() > 1e-12 * along_u.norm() * along_v.norm() && normal.norm() > 0) {
    box.axis[0] = along_u.normalized();
    box.axis[2] = normal.normalized();
    box.axis[1] = box.axis[2].cross(box.axis[0]);
  }
  box.lo.fill(std::numeric_limits<double>::infinity());
  box.hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < static_cast<std::size_t>((pu_ + 1) * (pv_ + 1)); ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      const double t = box.axis[k].dot(points[i]);
      box.lo[k] = std::min(box.lo[k], t);
      box.hi[k] = std::max(box.hi[k], t);
    }
  for (std::size_t k = 0; k < 3; ++k) {
    box.lo[k] -= margin_;
    box.hi[k] += margin_;
  }
  return box;
}

SurfaceProjector::SurfaceProjector(const BSplineSurface& surface, const ClosestPointOptions& options)
    : surface_(&surface), options_(options), pu_(surface.degree_u()), pv_(surface.degree_v()) {
  if (surface.knots_u() == clamped_uniform_knots(pu_, surface.n_u()) && surface.knots_v() == clamped_uniform_knots(pv_, surface.n_v()))
    uniform_ = std::make_shared<const UniformSurface>(surface);  // else the general evaluation
  breaks_u_ = breakpoints(surface.knots_u(), pu_, surface.n_u());
  breaks_v_ = breakpoints(surface.knots_v(), pv_, surface.n_v());
  spans_u_ = breaks_u_.size() - 1;
  spans_v_ = breaks_v_.size() - 1;
  double size = 0;
  for (const Vec3& x : surface.control_points()) size = std::max(size, x.lpNorm<Eigen::Infinity>());
  margin_ = 1e-12 * (1 + size);

  // Bezier extraction: the columns along u, then the rows of the result along v.
  const std::size_t rows = spans_u_ * static_cast<std::size_t>(pu_) + 1, cols = spans_v_ * static_cast<std::size_t>(pv_) + 1;
  std::vector<Vec3> by_u(rows * static_cast<std::size_t>(surface.n_v()));
  for (int j = 0; j < surface.n_v(); ++j) {
    std::vector<Vec3> column;
    for (int i = 0; i < surface.n_u(); ++i) column.push_back(surface.control_point(i, j));
    const std::vector<Vec3> segments = bezier_segments(surface.knots_u(), pu_, std::move(column));
    MESHFIT_ENSURE(segments.size() == rows, "Bezier extraction along u");
    for (std::size_t a = 0; a < rows; ++a) by_u[a * static_cast<std::size_t>(surface.n_v()) + static_cast<std::size_t>(j)] = segments[a];
  }
  // Then each span's block on its own, and its box.
  std::vector<Vec3> grid(rows * cols);
  for (std::size_t a = 0; a < rows; ++a) {
    std::vector<Vec3> row(by_u.begin() + static_cast<std::ptrdiff_t>(a * static_cast<std::size_t>(surface.n_v())),
                          by_u.begin() + static_cast<std::ptrdiff_t>((a + 1) * static_cast<std::size_t>(surface.n_v())));
    const std::vector<Vec3> segments = bezier_segments(surface.knots_v(), pv_, std::move(row));
    MESHFIT_ENSURE(segments.size() == cols, "Bezier extraction along v");
    std::copy(segments.begin(), segments.end(), grid.begin() + static_cast<std::ptrdiff_t>(a * cols));
  }
  const auto n_points = static_cast<std::size_t>((pu_ + 1) * (pv_ + 1));
  bezier_.reserve(spans_u_ * spans_v_ * n_points);
  boxes_.reserve(spans_u_ * spans_v_);
  for (std::size_t a = 0; a < spans_u_; ++a)
    for (std::size_t b = 0; b < spans_v_; ++b) {
      for (int i = 0; i <= pu_; ++i)
        for (int j = 0; j <= pv_; ++j)
          bezier_.push_back(grid[(a * static_cast<std::size_t>(pu_) + static_cast<std::size_t>(i)) * cols + b * static_cast<std::size_t>(pv_) + static_cast<std::size_t>(j)]);
      boxes_.push_back(piece_box(bezier_.data() + bezier_.size() - n_points));
    }
}

namespace {

// A surface seen on a sub-rectangle of its domain: the Newton iteration bound to a piece.
template <class Surface>
struct RestrictedSurface {
  const Surface& surface;
  double u0, u1, v0, v1;
  double u_min() const { return u0; }
  double u_max() const { return u1; }
  double v_min() const { return v0; }
  double v_max() const { return v1; }
  Vec3 evaluate(double u, double v) const { return surface.evaluate(u, v); }
  SurfaceDerivatives evaluate_derivatives(double u, double v) const { return surface.evaluate_derivatives(u, v); }
};

// Bounds on a Bezier piece with control points b ((pu + 1) x (pv + 1), row-major along s), for
// f(s, t) = |S(s, t) - q|^2 in the piece's own parameters (s, t) in [0,1]^2. Its half Hessian is
// J^T J + [(S - q) . S_xy]; the derivatives' control points (convex hulls) bound
//   |J w| >= sigma = sigma_min(J at the mean derivatives) - sqrt(e_s^2 + e_t^2) for every unit w,
//     where e_s (e_t) bounds |P (S_s - mean)| (|P (S_t - mean)|) on the piece, P the projection
//     onto the plane of the mean derivatives (|J w| >= |P J w|, and P J_mean = J_mean: the
//     tangents' turning with the surface's bending is normal to that plane to first order and
//     drops out; without P the bound is far smaller than sigma_up on curved pieces); so also
//     |S(x) - S(y)| >= sigma |x - y| (the mean value theorem: the segment's mean Jacobian is in
//     the same hull),
//   |J w| <= sigma_up = sqrt(max |S_s|^2 + max |S_t|^2), and
//   |w^T [(S - q) . S_xy] w| <= |S - q| * hessian, hessian = sqrt(M_ss^2 + 2 M_st^2 + M_tt^2), M
//     the second derivatives' bounds;
// and residual = max |S - q| over the piece (at a control point).
struct PieceBounds {
  double sigma, sigma_up, hessian, residual;
  //! f is strictly convex where |S - q| <= r (with 1% to spare).
  bool convex_within(double r) const { return sigma > 0 && sigma * sigma > 1.01 * r * hessian; }
};

PieceBounds piece_bounds(const Vec3* b, int pu, int pv, const Vec3& q) {
  const auto at = [&](int i, int j) -> const Vec3& { return b[i * (pv + 1) + j]; };
  double residual2 = 0;
  for (int k = 0; k < (pu + 1) * (pv + 1); ++k) residual2 = std::max(residual2, (b[k] - q).squaredNorm());
  Vec3 mean_s = Vec3::Zero(), mean_t = Vec3::Zero();
  for (int i = 0; i < pu; ++i)
    for (int j = 0; j <= pv; ++j) mean_s += at(i + 1, j) - at(i, j);
  for (int i = 0; i <= pu; ++i)
    for (int j = 0; j < pv; ++j) mean_t += at(i, j + 1) - at(i, j);
  mean_s *= static_cast<double>(pu) / (pu * (pv + 1));
  mean_t *= static_cast<double>(pv) / ((pu + 1) * pv);
  // The unit normal of the mean derivatives' plane (zero when they are parallel: then P = I).
  Vec3 normal = mean_s.cross(mean_t);
  const double normal_norm = normal.norm();
  normal = normal_norm > 0 ? Vec3(normal / normal_norm) : Vec3::Zero();
  const auto in_plane2 = [&](const Vec3& e) { return (e - normal.dot(e) * normal).squaredNorm(); };
  double e_s = 0, e_t = 0, max_s = 0, max_t = 0, m_ss = 0, m_st = 0, m_tt = 0;
  for (int i = 0; i < pu; ++i)
    for (int j = 0; j <= pv; ++j) {
      const Vec3 d = pu * (at(i + 1, j) - at(i, j));
      e_s = std::max(e_s, in_plane2(d - mean_s));
      max_s = std::max(max_s, d.squaredNorm());
    }
  for (int i = 0; i <= pu; ++i)
    for (int j = 0; j < pv; ++j) {
      const Vec3 d = pv * (at(i, j + 1) - at(i, j));
      e_t = std::max(e_t, in_plane2(d - mean_t));
      max_t = std::max(max_t, d.squaredNorm());
    }
  for (int i = 0; i + 1 < pu; ++i)
    for (int j = 0; j <= pv; ++j)
      m_ss = std::max(m_ss, (pu * (pu - 1) * (at(i + 2, j) - 2 * at(i + 1, j) + at(i, j))).squaredNorm());
  for (int i = 0; i <= pu; ++i)
    for (int j = 0; j + 1 < pv; ++j)
      m_tt = std::max(m_tt, (pv * (pv - 1) * (at(i, j + 2) - 2 * at(i, j + 1) + at(i, j))).squaredNorm());
  for (int i = 0; i < pu; ++i)
    for (int j = 0; j < pv; ++j)
      m_st = std::max(m_st, (pu * pv * (at(i + 1, j + 1) - at(i + 1, j) - at(i, j + 1) + at(i, j))).squaredNorm());
  // Smallest singular value of [mean_s mean_t]: the smaller eigenvalue of its Gram matrix.
  const double g11 = mean_s.squaredNorm(), g12 = mean_s.dot(mean_t), g22 = mean_t.squaredNorm();
  const double half_trace = 0.5 * (g11 + g22);
  const double lambda_min = half_trace - std::sqrt(std::max(0.0, half_trace * half_trace - (g11 * g22 - g12 * g12)));
  return {std::sqrt(std::max(0.0, lambda_min)) - std::sqrt(e_s + e_t), std::sqrt(max_s + max_t), std::sqrt(m_ss + 2 * m_st + m_tt),
          std::sqrt(residual2)};
}

}  // namespace

SurfaceClosestPoint SurfaceProjector::descend(const Vec3& query, double u, double v, const double* bounds) const {
  if (!uniform_)
    return bounds ? detail::surface_newton(RestrictedSurface<BSplineSurface>{*surface_, bounds[0], bounds[1], bounds[2], bounds[3]}, query, u, v, options_)
                  : refine_closest_point(*surface_, query, u, v, options_);
  SurfaceClosestPoint r = bounds ? detail::surface_newton(RestrictedSurface<UniformSurface>{*uniform_, bounds[0], bounds[1], bounds[2], bounds[3]}, query, u, v, options_)
                                 : refine_closest_point(*uniform_, query, u, v, options_);
  r.point = surface_->evaluate(r.u, r.v);  // the exact evaluation, as the surface's other users see it
  r.distance = (query - r.point).norm();
  return r;
}

SurfaceClosestPoint SurfaceProjector::closest_point(const Vec3& query) const {
  constexpr int max_depth = 12;             // levels of splitting below a knot span
  constexpr std::size_t max_pieces = 4096;  // per query, beyond which pieces are not split
  struct Piece {
    double u0, u1, v0, v1;
    int depth;
    bool span;           // a whole span: its points at `offset` in bezier_, else in the pool
    std::size_t offset;
  };
  const auto n_points = static_cast<std::size_t>((pu_ + 1) * (pv_ + 1));
  // Per-thread buffers, reused by every query.
  thread_local std::vector<Piece> pieces;
  thread_local std::vector<Vec3> pool;
  thread_local std::vector<std::pair<double, std::size_t>> heap;  // (squared box distance, piece), nearest on top
  thread_local std::vector<Vec3> parent;
  pieces.clear();
  pool.clear();
  heap.clear();
  parent.resize(n_points);
  const auto nearer = std::greater<>();

  for (std::size_t a = 0; a < spans_u_; ++a)
    for (std::size_t b = 0; b < spans_v_; ++b) {
      const std::size_t s = a * spans_v_ + b;
      pieces.push_back({breaks_u_[a], breaks_u_[a + 1], breaks_v_[b], breaks_v_[b + 1], 0, true, s * n_points});
      heap.emplace_back(boxes_[s].squared_distance(query), pieces.size() - 1);
    }
  std::make_heap(heap.begin(), heap.end(), nearer);

  SurfaceClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  const auto bound = [&] {
    const double d = std::max(0.0, best.distance - margin_);
    return d * d;
  };
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), nearer);
    const std::size_t index = heap.back().second;
    if (heap.back().first >= bound()) break;  // every piece left is at least as far
    heap.pop_back();
    const Piece piece = pieces[index];
    // A copy: splitting grows the pool.
    std::copy_n((piece.span ? bezier_.begin() : pool.begin()) + static_cast<std::ptrdiff_t>(piece.offset), n_points, parent.begin());
    const double um = 0.5 * (piece.u0 + piece.u1), vm = 0.5 * (piece.v0 + piece.v1);
    // A piece on which the distance has one minimum is solved exactly there (Newton bound to the
    // piece); so is one that may not be split further. Another is split, after a free descent from
    // the first one's centre, which usually finds the answer and so the bound.
    const bool last = piece.depth >= max_depth || pieces.size() + 4 > max_pieces;
    const double rect[4] = {piece.u0, piece.u1, piece.v0, piece.v1};
    // Newton on the piece starts from the best point so far when it lies on the piece (a child of
    // the piece it was found on, or a neighbour sharing its side): there it has usually converged
    // already, one step instead of four or five from the centre.
    const bool from_best = best.u >= piece.u0 && best.u <= piece.u1 && best.v >= piece.v0 && best.v <= piece.v1 &&
                           best.distance < std::numeric_limits<double>::infinity();
    const double su = from_best ? best.u : um, sv = from_best ? best.v : vm;
    const PieceBounds bounds = piece_bounds(parent.data(), pu_, pv_, query);
    if (last || bounds.convex_within(bounds.residual)) {
      const SurfaceClosestPoint r = descend(query, su, sv, rect);
      if (r.distance < best.distance) best = r;
      continue;
    }
    // Not convex on the whole piece, but maybe where the answer can be: with x* Newton's point on
    // the piece at distance d*, and d = min(d*, best), a point x nearer than d has
    // sigma |x - x*| <= |S(x) - S(x*)| <= |S(x) - q| + d* < d + d*, so it lies in the disk of
    // radius rho = (d + d*) / sigma around x*, where |S - q| <= sigma_up rho + d*. Where f is convex
    // on that disk (a convex set holding x*, which is a minimum of f there), nothing in the piece
    // is nearer than d: the piece is done. From near the surface (a mesh vertex and its patch),
    // d* is the vertex's small distance, and this holds on far larger pieces than the whole-piece
    // test, so far fewer pieces are split.
    if (bounds.sigma > 0) {
      const SurfaceClosestPoint r = descend(query, su, sv, rect);
      const double d = std::min(r.distance, best.distance);
      const double rho = (d + r.distance) / bounds.sigma;
      if (r.distance < best.distance) best = r;
      if (bounds.convex_within(bounds.sigma_up * rho + r.distance)) continue;
    }
    if (!(best.distance < std::numeric_limits<double>::infinity())) best = descend(query, um, vm, nullptr);

    // Split into four at the middle: along u (each column), then each half along v (each row).
    const std::size_t first = pool.size();
    pool.resize(first + 6 * n_points);  // four children, then two half-splits as scratch
    Vec3* half_left = pool.data() + first + 4 * n_points;
    Vec3* half_right = half_left + n_points;
    const auto stride = static_cast<std::size_t>(pv_ + 1);
    for (int j = 0; j <= pv_; ++j)
      de_casteljau_halves(parent.data() + j, stride, pu_, half_left + j, half_right + j, stride);
    Vec3* children = pool.data() + first;
    for (int h = 0; h < 2; ++h) {
      const Vec3* half = h == 0 ? half_left : half_right;
      Vec3* low = children + static_cast<std::size_t>(2 * h) * n_points;
      Vec3* high = low + n_points;
      for (int i = 0; i <= pu_; ++i)
        de_casteljau_halves(half + static_cast<std::size_t>(i) * stride, 1, pv_, low + static_cast<std::size_t>(i) * stride,
                            high + static_cast<std::size_t>(i) * stride, 1);
    }
    pool.resize(first + 4 * n_points);
    const std::array<std::array<double, 4>, 4> rects{{{piece.u0, um, piece.v0, vm},
                                                      {piece.u0, um, vm, piece.v1},
                                                      {um, piece.u1, piece.v0, vm},
                                                      {um, piece.u1, vm, piece.v1}}};
    for (std::size_t c = 0; c < 4; ++c) {
      const double d2 = piece_box(pool.data() + first + c * n_points).squared_distance(query);
      if (d2 >= bound()) continue;
      pieces.push_back({rects[c][0], rects[c][1], rects[c][2], rects[c][3], piece.depth + 1, false, first + c * n_points});
      heap.emplace_back(d2, pieces.size() - 1);
      std::push_heap(heap.begin(), heap.end(), nearer);
    }
  }
  return best;
}

SurfaceClosestPoint closest_point(const BSplineSurface& surface, const Vec3& query, const ClosestPointOptions& options) {
  return SurfaceProjector(surface, options).closest_point(query);
}

}  // namespace meshfit
