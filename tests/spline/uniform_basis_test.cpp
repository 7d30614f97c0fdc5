// The tabulated clamped uniform basis and the power-form surface agree with the textbook
// algorithms (basis_derivatives, BSplineSurface) to rounding, and project as refine_closest_point.

#include "meshfit/spline/uniform_basis.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "meshfit/core/error.h"
#include "meshfit/spline/basis.h"
#include "meshfit/spline/knot_vector.h"
#include "meshfit/spline/surface_newton.h"

namespace meshfit {
namespace {

TEST(UniformBasis, matches_basis_derivatives_for_every_degree) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const int p : {1, 2, 3, 4, 5}) {
    for (const int n : {p + 1, p + 2, 10, 23}) {
      const UniformBasis basis(p, n, std::min(2, p));
      const std::vector<double> knots = clamped_uniform_knots(p, n);
      std::vector<double> u{0.0, 1.0, 0.5, knots[static_cast<std::size_t>(p + 1)]};
      for (int k = 0; k < 50; ++k) u.push_back(unit(rng));
      for (const double x : u) {
        const int order = basis.max_order();
        std::vector<double> fast(static_cast<std::size_t>((order + 1) * (p + 1))), exact(fast.size());
        const int first = basis.evaluate(x, order, fast);
        const int span = find_span(knots, p, x);
        basis_derivatives(knots, p, span, x, order, exact);
        ASSERT_EQ(first, span - p) << "p " << p << " n " << n << " u " << x;
        for (int d = 0; d <= order; ++d)
          for (int j = 0; j <= p; ++j) {
            const double scale = std::pow(static_cast<double>(n - p), d);  // derivatives grow like spans^d
            const auto e = static_cast<std::size_t>(d * (p + 1) + j);
            EXPECT_NEAR(fast[e], exact[e], 1e-13 * scale) << "p " << p << " n " << n << " u " << x << " order " << d << " j " << j;
          }
      }
    }
  }
}

TEST(UniformBasis, clamps_parameters_outside_the_domain) {
  const UniformBasis basis(3, 8);
  std::array<double, 12> below{}, at0{}, above{}, at1{};
  EXPECT_EQ(basis.evaluate(-0.5, 2, below), basis.evaluate(0.0, 2, at0));
  EXPECT_EQ(basis.evaluate(1.5, 2, above), basis.evaluate(1.0, 2, at1));
  EXPECT_EQ(below, at0);
  EXPECT_EQ(above, at1);
  EXPECT_THROW(UniformBasis(3, 3), InvalidInputError);
  EXPECT_THROW(UniformBasis(3, 8, 4), InvalidInputError);
}

BSplineSurface wavy_surface(int pu, int pv, int nu, int nv) {
  std::vector<Vec3> cp;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = std::numbers::pi * i / (nu - 1), t = static_cast<double>(j) / (nv - 1);
      cp.emplace_back(std::cos(a), std::sin(a) + 0.3 * t * (1 - t) + 0.05 * std::sin(7.0 * i * j), 2.0 * t);
    }
  return BSplineSurface(pu, pv, clamped_uniform_knots(pu, nu), clamped_uniform_knots(pv, nv), cp);
}

TEST(UniformSurface, matches_the_surface_and_its_derivatives) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& [pu, pv, nu, nv] : std::vector<std::array<int, 4>>{{3, 3, 10, 10}, {3, 2, 7, 9}, {1, 4, 5, 6}, {5, 3, 6, 4}}) {
    const BSplineSurface s = wavy_surface(pu, pv, nu, nv);
    const UniformSurface fast(s);
    for (int k = 0; k < 200; ++k) {
      const double u = k < 4 ? (k & 1) : unit(rng), v = k < 4 ? (k >> 1) : unit(rng);
      const SurfaceDerivatives a = fast.evaluate_derivatives(u, v), b = s.evaluate_derivatives(u, v);
      const double tol = 1e-12 * (nu + nv) * (nu + nv);
      EXPECT_LT((a.s - b.s).norm(), tol);
      EXPECT_LT((fast.evaluate(u, v) - b.s).norm(), tol);
      EXPECT_LT((a.s_u - b.s_u).norm(), tol);
      EXPECT_LT((a.s_v - b.s_v).norm(), tol);
      EXPECT_LT((a.s_uu - b.s_uu).norm(), tol);
      EXPECT_LT((a.s_uv - b.s_uv).norm(), tol);
      EXPECT_LT((a.s_vv - b.s_vv).norm(), tol);
    }
  }
}

TEST(UniformSurface, refuses_knots_that_are_not_clamped_uniform) {
  std::vector<double> knots{0, 0, 0, 0, 0.3, 1, 1, 1, 1};
  const BSplineSurface s(3, 3, knots, clamped_uniform_knots(3, 5), std::vector<Vec3>(25, Vec3::Zero()));
  EXPECT_THROW(UniformSurface{s}, InvalidInputError);
}

TEST(UniformSurface, closest_point_agrees_with_the_exact_surface) {
  const BSplineSurface s = wavy_surface(3, 3, 8, 7);
  const UniformSurface fast(s);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.05, 0.95), offset(-0.02, 0.02);
  for (int k = 0; k < 100; ++k) {
    const double u = unit(rng), v = unit(rng);
    const Vec3 q = s.evaluate(u, v) + offset(rng) * s.normal(u, v);
    const double u0 = u + offset(rng), v0 = v + offset(rng);
    const SurfaceClosestPoint a = refine_closest_point(fast, q, u0, v0), b = refine_closest_point(s, q, u0, v0);
    EXPECT_NEAR(a.u, b.u, 1e-10);
    EXPECT_NEAR(a.v, b.v, 1e-10);
    EXPECT_NEAR(a.distance, b.distance, 1e-12);
  }
}

//! A surface that counts its evaluations, for the Newton iteration's template.
struct CountingSurface {
  const UniformSurface& surface;
  mutable int points = 0, derivatives = 0;
  double u_min() const { return surface.u_min(); }
  double u_max() const { return surface.u_max(); }
  double v_min() const { return surface.v_min(); }
  double v_max() const { return surface.v_max(); }
  Vec3 evaluate(double u, double v) const { return ++points, surface.evaluate(u, v); }
  SurfaceDerivatives evaluate_derivatives(double u, double v) const { return ++derivatives, surface.evaluate_derivatives(u, v); }
};

TEST(UniformSurface, a_small_last_step_ends_at_the_same_point_without_an_evaluation) {
  // Given starts at most 2e-6 from the closest point (a later parameter correction's), and ones
  // 0.02 away
  const BSplineSurface s = wavy_surface(3, 3, 8, 7);
  const UniformSurface fast(s);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(0.05, 0.95), offset(-0.02, 0.02), nudge(-2e-6, 2e-6);
  const ClosestPointOptions full{.parameter_tolerance = 1e-9};
  ClosestPointOptions last = full;
  last.final_step = 1e-5;
  CountingSurface with_last{fast}, checked{fast};
  for (int k = 0; k < 200; ++k) {
    const double u = unit(rng), v = unit(rng);
    const Vec3 q = s.evaluate(u, v) + offset(rng) * s.normal(u, v);
    const SurfaceClosestPoint exact = refine_closest_point(fast, q, u, v, {.parameter_tolerance = 1e-14});
    for (const double d : {nudge(rng), offset(rng)}) {
      const double u0 = exact.u + d, v0 = exact.v - d;
      // When Newton's last step ends at the quadratic model's point
      const SurfaceClosestPoint a = detail::surface_newton(with_last, q, u0, v0, last);
      const SurfaceClosestPoint b = detail::surface_newton(checked, q, u0, v0, full);
      // Then the parameters are those of the checked iteration to its tolerance, and the point is
      // the surface's and the distance the checked one to the model's error (|D^3 S| |step|^3 / 6,
      // over 1e-14 at some of these queries, on a surface of size 1)
      EXPECT_NEAR(a.u, exact.u, 1e-9);
      EXPECT_NEAR(a.v, exact.v, 1e-9);
      EXPECT_LT((a.point - s.evaluate(a.u, a.v)).norm(), 1e-13);
      EXPECT_NEAR(a.distance, b.distance, 1e-13);
      EXPECT_NEAR(a.distance, (a.point - q).norm(), 1e-15);
      EXPECT_LE(a.distance, (s.evaluate(u0, v0) - q).norm() + 1e-15) << "never farther than the start";
    }
  }
  // And the last steps took neither derivatives nor a point: one evaluation (the start's
  // derivatives) per near query, against two with derivatives (the start, then the step that the
  // next one confirms)
  EXPECT_LT(with_last.derivatives + 150, checked.derivatives);
  EXPECT_EQ(with_last.points, 0);
}

}  // namespace
}  // namespace meshfit
