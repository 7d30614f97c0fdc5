#pragma once
// Internal to the spline module: the safeguarded Newton iteration of refine_closest_point, shared by
// BSplineSurface and UniformSurface.

#include <algorithm>
#include <cmath>
#include <limits>

#include "meshfit/spline/bspline_surface.h"

namespace meshfit::detail {

struct SurfaceState {
  double u;
  double v;
  Vec3 point;
  double f;  // |S(u, v) - q|^2
};

inline SurfaceClosestPoint finish(const SurfaceState& s) { return {s.u, s.v, s.point, std::sqrt(s.f)}; }

// Rounding error of |p - q|^2: steps that change it by less cannot be judged by its value, and
// are accepted (near the minimum the Newton step is then exact to rounding).
inline double rounding_noise(double f, const Vec3& q, const Vec3& p) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  return 8.0 * eps * (f + std::sqrt(f) * std::max(q.lpNorm<Eigen::Infinity>(), p.lpNorm<Eigen::Infinity>()));
}

enum class LineSearch {
  full_step,     //!< the full step decreased (or kept) the distance
  shorter_step,  //!< a halved step did
  too_small,     //!< the full step itself is below the tolerance
  no_decrease,   //!< every step down to the tolerance (or 60 halvings) moved away
};
inline bool moved(LineSearch r) { return r == LineSearch::full_step || r == LineSearch::shorter_step; }

// Moves s along (du, dv), halving until |S - q|^2 does not grow. The full step is tried with
// derivatives when `with_derivatives` (the next Newton iteration reuses them when it is accepted:
// `derivatives` then holds them and `have_derivatives` is set), the halved ones with the point alone.
template <class Surface>
[[gnu::always_inline]] inline LineSearch line_search(const Surface& surface, const Vec3& q, double du, double dv, double tol_u, double tol_v,
                       bool with_derivatives, SurfaceState& s, SurfaceDerivatives& derivatives, bool& have_derivatives) {
  double t = 1.0;
  for (int halving = 0; halving < 60; ++halving, t *= 0.5) {
    const double un = std::clamp(s.u + t * du, surface.u_min(), surface.u_max());
    const double vn = std::clamp(s.v + t * dv, surface.v_min(), surface.v_max());
    if (std::abs(un - s.u) <= tol_u && std::abs(vn - s.v) <= tol_v) return halving == 0 ? LineSearch::too_small : LineSearch::no_decrease;
    const bool full_derivatives = halving == 0 && with_derivatives;
    Vec3 pn;
    if (full_derivatives) {
      derivatives = surface.evaluate_derivatives(un, vn);
      pn = derivatives.s;
    } else {
      pn = surface.evaluate(un, vn);
    }
    const double fn = (pn - q).squaredNorm();
    if (fn <= s.f + rounding_noise(s.f, q, pn)) {
      s = {un, vn, pn, fn};
      have_derivatives = full_derivatives;
      return halving == 0 ? LineSearch::full_step : LineSearch::shorter_step;
    }
  }
  return LineSearch::no_decrease;
}

//! refine_closest_point (bspline_surface.h) for any surface type with evaluate, evaluate_derivatives
//! and the domain bounds.
template <class Surface>
SurfaceClosestPoint surface_newton(const Surface& surface, const Vec3& query, double u_start, double v_start,
                                   const ClosestPointOptions& options) {
  const double lo_u = surface.u_min();
  const double hi_u = surface.u_max();
  const double lo_v = surface.v_min();
  const double hi_v = surface.v_max();
  const double tol_u = options.parameter_tolerance * (hi_u - lo_u);
  const double tol_v = options.parameter_tolerance * (hi_v - lo_v);
  SurfaceState s{std::clamp(u_start, lo_u, hi_u), std::clamp(v_start, lo_v, hi_v), Vec3::Zero(), 0.0};
  // The start's derivatives hold its point (bitwise the same as evaluate).
  SurfaceDerivatives d = surface.evaluate_derivatives(s.u, s.v);
  s.point = d.s;
  s.f = (s.point - query).squaredNorm();
  bool have_derivatives = true;  // d holds the derivatives at s
  // A line search's derivatives at its full step (read only when it sets have_derivatives);
  // initialized once, so that the compiler, inlining line_search, sees no read of unset values.
  SurfaceDerivatives d_next{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  for (int it = 0; it < options.max_iterations; ++it) {
    if (!have_derivatives) d = surface.evaluate_derivatives(s.u, s.v);
    have_derivatives = false;
    const Vec3 r = d.s - query;
    // Half the gradient and Hessian of f = |S - q|^2; the Gauss-Newton part drops the r terms.
    const double g_u = d.s_u.dot(r);
    const double g_v = d.s_v.dot(r);
    const double a_uu = d.s_u.squaredNorm();
    const double a_uv = d.s_u.dot(d.s_v);
    const double a_vv = d.s_v.squaredNorm();
    const double h_uu = a_uu + d.s_uu.dot(r);
    const double h_uv = a_uv + d.s_uv.dot(r);
    const double h_vv = a_vv + d.s_vv.dot(r);
    // A parameter at a bound whose descent direction leaves the domain is held there.
    const bool free_u = !((s.u <= lo_u && g_u > 0.0) || (s.u >= hi_u && g_u < 0.0));
    const bool free_v = !((s.v <= lo_v && g_v > 0.0) || (s.v >= hi_v && g_v < 0.0));
    const double gu = free_u ? g_u : 0.0;
    const double gv = free_v ? g_v : 0.0;
    if (gu == 0.0 && gv == 0.0) break;

    // Step of the quadratic model with matrix [[m_uu, m_uv], [m_uv, m_vv]] on the free parameters;
    // false when that matrix is not positive definite there.
    auto model_step = [&](double m_uu, double m_uv, double m_vv, double& step_u, double& step_v) {
      step_u = step_v = 0.0;
      if (free_u && free_v) {
        const double det = m_uu * m_vv - m_uv * m_uv;
        if (!(m_uu > 0.0) || !(det > 1e-14 * m_uu * m_vv)) return false;
        step_u = -(m_vv * gu - m_uv * gv) / det;
        step_v = -(m_uu * gv - m_uv * gu) / det;
      } else if (free_u) {
        if (!(m_uu > 0.0)) return false;
        step_u = -gu / m_uu;
      } else {
        if (!(m_vv > 0.0)) return false;
        step_v = -gv / m_vv;
      }
      return true;
    };
    double step_u = 0.0;
    double step_v = 0.0;
    const bool newton = model_step(h_uu, h_uv, h_vv, step_u, step_v);
    if (!newton && !model_step(a_uu, a_uv, a_vv, step_u, step_v)) {
      // Steepest descent, scaled to parameter units by the first derivatives' size.
      const double scale = a_uu + a_vv;
      if (!(scale > 0.0)) break;
      step_u = -gu / scale;
      step_v = -gv / scale;
    }
    // A step this small is the last (options.final_step). A Newton step inside the domain ends
    // there with the point of the quadratic Taylor model at s (the derivatives in hand), no
    // evaluation: its error is at most |D^3 S| |step|^3 / 6, with the step below final_step of the
    // domain (1e-5 in the fit: 2e-16 times the third derivatives in domain units), and the model
    // decreases along the step (the Hessian is positive definite). Any other last step is tried
    // with the point alone and kept without a further iteration when it does not move away.
    const bool last = std::abs(step_u) <= options.final_step * (hi_u - lo_u) && std::abs(step_v) <= options.final_step * (hi_v - lo_v);
    if (last && newton) {
      const double un = s.u + step_u, vn = s.v + step_v;
      if (un >= lo_u && un <= hi_u && vn >= lo_v && vn <= hi_v) {
        const Vec3 pn = d.s + step_u * d.s_u + step_v * d.s_v +
                        0.5 * ((step_u * step_u) * d.s_uu + (2.0 * step_u * step_v) * d.s_uv + (step_v * step_v) * d.s_vv);
        s = {un, vn, pn, (pn - query).squaredNorm()};
        break;
      }
    }
    SurfaceState next = s;
    const LineSearch along_model = line_search(surface, query, step_u, step_v, tol_u, tol_v, !last, next, d_next, have_derivatives);
    if (moved(along_model)) {
      if (have_derivatives) d = d_next;
      s = next;
      if (last && along_model == LineSearch::full_step) break;
      continue;
    }
    if (last && along_model == LineSearch::too_small) break;
    // No decrease along the model step: one try along the gradient before giving up.
    const double scale = a_uu + a_vv;
    if (!(scale > 0.0)) break;
    next = s;
    if (!moved(line_search(surface, query, -gu / scale, -gv / scale, tol_u, tol_v, true, next, d_next, have_derivatives))) break;
    if (have_derivatives) d = d_next;
    s = next;
  }
  return finish(s);
}

}  // namespace meshfit::detail
