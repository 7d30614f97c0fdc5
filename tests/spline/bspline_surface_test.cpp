// B-spline surfaces: corners and boundaries exactly the boundary control points, polynomial
// reproduction, derivatives against finite differences, normals, closest point.

#include "meshfit/spline/bspline_surface.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "meshfit/core/error.h"
#include "meshfit/spline/basis.h"
#include "meshfit/spline/knot_vector.h"

namespace meshfit {
namespace {

// A bent control net: a half cylinder (angle along u) whose axis sags along v, with a ripple.
BSplineSurface bent_surface(int degree_u = 3, int degree_v = 3, int n_u = 8, int n_v = 7) {
  std::vector<Vec3> cp;
  for (int i = 0; i < n_u; ++i) {
    const double angle = std::numbers::pi * i / (n_u - 1);
    for (int j = 0; j < n_v; ++j) {
      const double t = static_cast<double>(j) / (n_v - 1);
      cp.emplace_back(std::cos(angle), std::sin(angle) + 0.4 * t * (1 - t) + 0.05 * std::sin(7.0 * i * j), 2.0 * t);
    }
  }
  return BSplineSurface(degree_u, degree_v, clamped_uniform_knots(degree_u, n_u), clamped_uniform_knots(degree_v, n_v),
                        cp);
}

// A gently curved sheet over [0,1]^2 in x and y, for points beyond the domain.
BSplineSurface sheet() {
  std::vector<Vec3> cp;
  const int n = 6;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = i / (n - 1.0);
      const double y = j / (n - 1.0);
      cp.emplace_back(x, y, 0.1 * std::sin(3 * x) * std::cos(2 * y));
    }
  return BSplineSurface::clamped_uniform(3, n, n, cp);
}

// The surface sampled on a (n_u + 1) x (n_v + 1) grid of its domain [0,1]^2, and the distance from
// a query to the nearest sample (an upper bound of its distance to the surface).
std::vector<Vec3> dense_samples(const BSplineSurface& s, int n_u, int n_v) {
  std::vector<Vec3> dense;
  for (int i = 0; i <= n_u; ++i)
    for (int j = 0; j <= n_v; ++j) dense.push_back(s.evaluate(static_cast<double>(i) / n_u, static_cast<double>(j) / n_v));
  return dense;
}

double nearest_sample_distance(const std::vector<Vec3>& dense, const Vec3& query) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& p : dense) best = std::min(best, (p - query).norm());
  return best;
}

void expect_bitwise_equal(const Vec3& a, const Vec3& b, const std::string& where) {
  EXPECT_TRUE(a.x() == b.x() && a.y() == b.y() && a.z() == b.z())
      << where << ": " << a.transpose() << " vs " << b.transpose() << " (difference " << (a - b).norm() << ")";
}

}  // namespace

TEST(BSplineSurface, corners_are_the_corner_control_points) {
  for (int p = 1; p <= 5; ++p) {
    const BSplineSurface s = bent_surface(p, p, p + 3, p + 2);
    const int nu = s.n_u() - 1;
    const int nv = s.n_v() - 1;
    expect_bitwise_equal(s.evaluate(0, 0), s.control_point(0, 0), "(0,0)");
    expect_bitwise_equal(s.evaluate(1, 0), s.control_point(nu, 0), "(1,0)");
    expect_bitwise_equal(s.evaluate(0, 1), s.control_point(0, nv), "(0,1)");
    expect_bitwise_equal(s.evaluate(1, 1), s.control_point(nu, nv), "(1,1)");
    EXPECT_EQ(s.evaluate_derivatives(1, 1).s, s.control_point(nu, nv));
  }
}

TEST(BSplineSurface, row_major_layout_puts_i_along_u) {
  const BSplineSurface s = bent_surface(3, 2, 6, 5);
  ASSERT_EQ(s.control_points().size(), static_cast<std::size_t>(s.n_u() * s.n_v()));
  for (int i = 0; i < s.n_u(); ++i)
    for (int j = 0; j < s.n_v(); ++j)
      EXPECT_EQ(&s.control_point(i, j), &s.control_points()[static_cast<std::size_t>(i * s.n_v() + j)]);
  // Moving a control point with large i changes the surface near u = 1 only.
  BSplineSurface moved = s;
  moved.control_point(s.n_u() - 1, 2) += Vec3(0, 0, 1);
  EXPECT_EQ(moved.evaluate(0.1, 0.5), s.evaluate(0.1, 0.5));
  EXPECT_NE(moved.evaluate(0.95, 0.5), s.evaluate(0.95, 0.5));
}

TEST(BSplineSurface, boundary_curves_are_exactly_the_boundary_control_points) {
  for (auto [pu, pv] : {std::pair{1, 1}, {2, 3}, {3, 3}, {4, 2}, {5, 5}}) {
    const BSplineSurface s = bent_surface(pu, pv, pu + 4, pv + 3);
    const int nu = s.n_u();
    const int nv = s.n_v();
    const BSplineCurve u0 = s.boundary_curve(SurfaceBoundary::u_min);
    const BSplineCurve u1 = s.boundary_curve(SurfaceBoundary::u_max);
    const BSplineCurve v0 = s.boundary_curve(SurfaceBoundary::v_min);
    const BSplineCurve v1 = s.boundary_curve(SurfaceBoundary::v_max);
    ASSERT_EQ(u0.n_control_points(), nv);
    ASSERT_EQ(v0.n_control_points(), nu);
    EXPECT_EQ(u0.degree(), pv);
    EXPECT_EQ(v0.degree(), pu);
    for (int j = 0; j < nv; ++j) {
      expect_bitwise_equal(u0.control_points()[j], s.control_point(0, j), "u_min control point");
      expect_bitwise_equal(u1.control_points()[j], s.control_point(nu - 1, j), "u_max control point");
    }
    for (int i = 0; i < nu; ++i) {
      expect_bitwise_equal(v0.control_points()[i], s.control_point(i, 0), "v_min control point");
      expect_bitwise_equal(v1.control_points()[i], s.control_point(i, nv - 1), "v_max control point");
    }
    // The surface on its boundary evaluates bitwise equal to the boundary curve (exact C0 for
    // neighbours sharing those control points).
    for (int k = 0; k <= 97; ++k) {
      const double t = k / 97.0;
      expect_bitwise_equal(s.evaluate(0, t), u0.evaluate(t), "u = 0, v = " + std::to_string(t));
      expect_bitwise_equal(s.evaluate(1, t), u1.evaluate(t), "u = 1, v = " + std::to_string(t));
      expect_bitwise_equal(s.evaluate(t, 0), v0.evaluate(t), "v = 0, u = " + std::to_string(t));
      expect_bitwise_equal(s.evaluate(t, 1), v1.evaluate(t), "v = 1, u = " + std::to_string(t));
    }
  }
}

TEST(BSplineSurface, iso_curves_follow_the_surface) {
  const BSplineSurface s = bent_surface(3, 2, 7, 5);
  for (double c : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    const BSplineCurve along_v = s.iso_curve_u(c);
    const BSplineCurve along_u = s.iso_curve_v(c);
    for (int k = 0; k <= 50; ++k) {
      const double t = k / 50.0;
      EXPECT_LT((along_v.evaluate(t) - s.evaluate(c, t)).norm(), 1e-14);
      EXPECT_LT((along_u.evaluate(t) - s.evaluate(t, c)).norm(), 1e-14);
    }
  }
}

TEST(BSplineSurface, greville_net_reproduces_a_bilinear_map) {
  for (auto [pu, pv] : {std::pair{1, 1}, {2, 3}, {3, 3}, {5, 4}}) {
    const std::vector<double> ku = clamped_uniform_knots(pu, pu + 4);
    const std::vector<double> kv = clamped_uniform_knots(pv, pv + 3);
    const std::vector<double> gu = greville_abscissae(ku, pu);
    const std::vector<double> gv = greville_abscissae(kv, pv);
    std::vector<Vec3> cp;
    for (double a : gu)
      for (double b : gv) cp.emplace_back(a, b, 1.0 + 2.0 * a - b + 3.0 * a * b);
    const BSplineSurface s(pu, pv, ku, kv, cp);
    for (int i = 0; i <= 30; ++i)
      for (int j = 0; j <= 30; ++j) {
        const double u = i / 30.0;
        const double v = j / 30.0;
        EXPECT_LT((s.evaluate(u, v) - Vec3(u, v, 1.0 + 2.0 * u - v + 3.0 * u * v)).norm(), 1e-14);
      }
  }
}

TEST(BSplineSurface, least_squares_fit_reproduces_a_bicubic_height_field) {
  // Given samples of a bicubic polynomial height z(u, v), when the control net is fitted by
  // least squares, then the surface reproduces it (with its derivatives) everywhere.
  const auto z = [](double u, double v) {
    return 0.3 - u + 2 * v + u * v - 1.5 * u * u * v + 0.7 * u * u * u * v * v * v - v * v * v + 0.2 * u * u * u;
  };
  const int p = 3;
  const int n = 6;
  const std::vector<double> knots = clamped_uniform_knots(p, n);
  const int m = 30;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m * m, n * n);
  Eigen::MatrixXd b(m * m, 3);
  std::vector<double> nu(p + 1), nv(p + 1);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < m; ++c) {
      const double u = (r + 0.5) / m;
      const double v = (c + 0.5) / m;
      const int su = find_span(knots, p, u);
      const int sv = find_span(knots, p, v);
      basis_functions(knots, p, su, u, nu);
      basis_functions(knots, p, sv, v, nv);
      for (int i = 0; i <= p; ++i)
        for (int j = 0; j <= p; ++j) a(r * m + c, (su - p + i) * n + (sv - p + j)) = nu[i] * nv[j];
      b.row(r * m + c) << u, v, z(u, v);
    }
  const Eigen::MatrixXd x = a.colPivHouseholderQr().solve(b);
  std::vector<Vec3> cp;
  for (int k = 0; k < n * n; ++k) cp.push_back(x.row(k).transpose());
  const BSplineSurface s = BSplineSurface::clamped_uniform(p, n, n, cp);
  double max_error = 0.0;
  double max_slope_error = 0.0;
  const double h = 1e-7;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 100; ++j) {
      const double u = i / 100.0;
      const double v = j / 100.0;
      max_error = std::max(max_error, (s.evaluate(u, v) - Vec3(u, v, z(u, v))).norm());
      const SurfaceDerivatives d = s.evaluate_derivatives(u, v);
      const double ui = std::clamp(u, h, 1 - h);
      const double zu = (z(ui + h, v) - z(ui - h, v)) / (2 * h);
      max_slope_error = std::max(max_slope_error, (d.s_u - Vec3(1, 0, zu)).norm());
    }
  EXPECT_LT(max_error, 1e-10);
  EXPECT_LT(max_slope_error, 1e-6);  // limited by the finite difference of z
}

TEST(BSplineSurface, derivatives_match_central_differences) {
  const double h = 1e-5;
  for (auto [pu, pv] : {std::pair{1, 2}, {2, 2}, {3, 3}, {2, 4}, {5, 3}}) {
    SCOPED_TRACE("degrees " + std::to_string(pu) + ", " + std::to_string(pv));
    const BSplineSurface s = bent_surface(pu, pv, 8, 7);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> t(0.0, 1.0);
    int tested = 0;
    while (tested < 100) {
      const double u = t(rng);
      const double v = t(rng);
      // Stay clear of knots, where derivatives of order >= degree jump.
      const auto near_knot = [&](const std::vector<double>& k, double x) {
        for (double kk : k)
          if (std::abs(kk - x) < 3 * h) return true;
        return false;
      };
      if (near_knot(s.knots_u(), u) || near_knot(s.knots_v(), v)) continue;
      ++tested;
      const SurfaceDerivatives d = s.evaluate_derivatives(u, v);
      const SurfaceDerivatives up = s.evaluate_derivatives(u + h, v);
      const SurfaceDerivatives um = s.evaluate_derivatives(u - h, v);
      const SurfaceDerivatives vp = s.evaluate_derivatives(u, v + h);
      const SurfaceDerivatives vm = s.evaluate_derivatives(u, v - h);
      const double tol = 1e-5;
      EXPECT_EQ(d.s, s.evaluate(u, v));  // bitwise: both sum in the same order
      EXPECT_LT((d.s_u - (up.s - um.s) / (2 * h)).norm(), tol * (1 + d.s_u.norm()));
      EXPECT_LT((d.s_v - (vp.s - vm.s) / (2 * h)).norm(), tol * (1 + d.s_v.norm()));
      EXPECT_LT((d.s_uu - (up.s_u - um.s_u) / (2 * h)).norm(), tol * (1 + d.s_uu.norm()));
      EXPECT_LT((d.s_vv - (vp.s_v - vm.s_v) / (2 * h)).norm(), tol * (1 + d.s_vv.norm()));
      EXPECT_LT((d.s_uv - (vp.s_u - vm.s_u) / (2 * h)).norm(), tol * (1 + d.s_uv.norm()));
      EXPECT_LT((d.s_uv - (up.s_v - um.s_v) / (2 * h)).norm(), tol * (1 + d.s_uv.norm()));
      // The general routine agrees with the struct and gives higher orders too.
      std::vector<Vec3> all(16), all_p(16), all_m(16);
      s.evaluate_derivatives(u, v, 3, all);
      s.evaluate_derivatives(u + h, v, 3, all_p);
      s.evaluate_derivatives(u - h, v, 3, all_m);
      EXPECT_LT((all[1 * 4 + 1] - d.s_uv).norm(), 1e-12 * (1 + d.s_uv.norm()));
      // d3S/du2dv from d2S/dudv.
      EXPECT_LT((all[2 * 4 + 1] - (all_p[1 * 4 + 1] - all_m[1 * 4 + 1]) / (2 * h)).norm(), tol * (1 + all[9].norm()));
      EXPECT_EQ(all[2 * 4 + 2], Vec3::Zero());  // total order 4 > 3 is not computed
    }
  }
}

TEST(BSplineSurface, normal_is_unit_and_orthogonal_to_the_tangents) {
  const BSplineSurface s = bent_surface();
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) {
      const double u = i / 20.0;
      const double v = j / 20.0;
      const Vec3 n = s.normal(u, v);
      const SurfaceDerivatives d = s.evaluate_derivatives(u, v);
      EXPECT_NEAR(n.norm(), 1.0, 1e-14);
      EXPECT_LT(std::abs(n.dot(d.s_u)), 1e-13 * d.s_u.norm());
      EXPECT_LT(std::abs(n.dot(d.s_v)), 1e-13 * d.s_v.norm());
      EXPECT_GT(n.dot(d.s_u.cross(d.s_v)), 0.0);
    }
  // A flat square with u along x and v along y faces +z.
  EXPECT_LT((sheet().normal(0.0, 0.0) - sheet().normal(0.0, 0.0).z() * Vec3::UnitZ()).norm(), 0.5);
  EXPECT_GT(sheet().normal(0.5, 0.5).z(), 0.9);
}

TEST(BSplineSurface, normal_at_a_collapsed_edge_is_finite) {
  // Given a net whose whole u = 0 row is one point (a triangle-like patch), the normal there
  // still comes out as a unit vector close to the neighbouring normals.
  std::vector<Vec3> cp;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const double r = i / 4.0;
      const double a = 0.3 + j * 0.25;
      cp.emplace_back(r * std::cos(a), r * std::sin(a), 0.2 * r * r);
    }
  const BSplineSurface s = BSplineSurface::clamped_uniform(3, 5, 5, cp);
  for (double v : {0.0, 0.4, 1.0}) {
    const Vec3 n = s.normal(0.0, v);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    EXPECT_GT(n.dot(s.normal(0.01, 0.5)), 0.9);
  }
}

TEST(BSplineSurface, constructor_rejects_inconsistent_input) {
  const std::vector<double> k4 = clamped_uniform_knots(3, 4);
  EXPECT_THROW(BSplineSurface(3, 3, k4, k4, std::vector<Vec3>(15, Vec3::Zero())), InvalidInputError);
  EXPECT_THROW(BSplineSurface(3, 3, k4, {0, 1, 2, 3, 4, 5, 6, 7}, std::vector<Vec3>(16, Vec3::Zero())),
               InvalidInputError);
  std::vector<Vec3> bad(16, Vec3::Zero());
  bad[5].z() = std::numeric_limits<double>::infinity();
  try {
    BSplineSurface(3, 3, k4, k4, bad);
    ADD_FAILURE() << "no error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("(1, 1)"), std::string::npos) << e.what();
  }
}

TEST(BSplineSurfaceClosestPoint, residual_is_orthogonal_and_beats_dense_sampling) {
  const BSplineSurface s = bent_surface();
  const std::vector<Vec3> dense = dense_samples(s, 400, 400);
  const SurfaceProjector projector(s);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> x(-1.6, 1.6), y(-0.5, 1.8), z(-0.5, 2.5);
  int interior = 0;
  for (int q = 0; q < 200; ++q) {
    const Vec3 query(x(rng), y(rng), z(rng));
    const SurfaceClosestPoint r = projector.closest_point(query);
    const double brute = nearest_sample_distance(dense, query);
    EXPECT_LE(r.distance, brute + 1e-12) << "query " << query.transpose();
    EXPECT_EQ(r.point, s.evaluate(r.u, r.v));
    EXPECT_NEAR(r.distance, (query - r.point).norm(), 1e-15);
    ASSERT_TRUE(r.u >= 0.0 && r.u <= 1.0 && r.v >= 0.0 && r.v <= 1.0);
    // First-order optimality: the residual has no component along a free tangent, and points
    // out of the domain along a clamped one.
    const SurfaceDerivatives d = s.evaluate_derivatives(r.u, r.v);
    const Vec3 res = query - r.point;
    const double gu = res.dot(d.s_u);
    const double gv = res.dot(d.s_v);
    const double tol = 1e-10 * (1 + r.distance);
    if (r.u > 0.0 && r.u < 1.0) { EXPECT_LT(std::abs(gu), tol * d.s_u.norm()); }
    if (r.u == 0.0) { EXPECT_LE(gu, tol); }
    if (r.u == 1.0) { EXPECT_GE(gu, -tol); }
    if (r.v > 0.0 && r.v < 1.0) { EXPECT_LT(std::abs(gv), tol * d.s_v.norm()); }
    if (r.v == 0.0) { EXPECT_LE(gv, tol); }
    if (r.v == 1.0) { EXPECT_GE(gv, -tol); }
    if (r.u > 0.0 && r.u < 1.0 && r.v > 0.0 && r.v < 1.0) ++interior;
    // The free function agrees with the projector.
    if (q % 20 == 0) { EXPECT_EQ(closest_point(s, query).distance, r.distance); }
  }
  EXPECT_GT(interior, 50);  // the sample really exercises interior projections
}

TEST(BSplineSurfaceClosestPoint, finds_a_fold_narrower_than_any_sample_grid) {
  // Given a flat sheet z = 0 whose knots cluster five spans of width 1e-5 after u = 0.5, and one
  // control point whose basis function lives on four of them raised to z = 3 (a fin 4e-5 wide and
  // about 2 high, which a 1000 x 1000 sample grid steps over), a query just above the fin's top
  // projects onto the fin, not onto the sheet about 2 below.
  const std::vector<double> ku{0, 0, 0, 0, 0.25, 0.5, 0.5 + 1e-5, 0.5 + 2e-5, 0.5 + 3e-5, 0.5 + 4e-5, 0.5 + 5e-5, 0.75, 1, 1, 1, 1};
  const std::vector<double> kv = clamped_uniform_knots(3, 6);
  const int n_u = static_cast<int>(ku.size()) - 4, n_v = 6;
  const std::vector<double> x = greville_abscissae(ku, 3);  // x(u) = u on the sheet
  std::vector<Vec3> cp;
  for (int i = 0; i < n_u; ++i)
    for (int j = 0; j < n_v; ++j) cp.emplace_back(x[static_cast<std::size_t>(i)], j / 5.0, i == 5 ? 3.0 : 0.0);
  const BSplineSurface s(3, 3, ku, kv, cp);
  double grid_best = std::numeric_limits<double>::infinity();
  const double u_top = 0.5 + 2e-5, v_top = 0.5;
  const Vec3 top = s.evaluate(u_top, v_top);
  ASSERT_GT(top.z(), 1.5);
  const Vec3 query = top + Vec3(0, 0, 0.01);
  for (int i = 0; i <= 1000; ++i)
    for (int j = 0; j <= 1000; ++j) grid_best = std::min(grid_best, (s.evaluate(i / 1000.0, j / 1000.0) - query).norm());
  ASSERT_GT(grid_best, 1.0);  // the grid does miss it
  const SurfaceClosestPoint r = SurfaceProjector(s).closest_point(query);
  EXPECT_LE(r.distance, 0.01 + 1e-12);
  EXPECT_GT(r.u, 0.5);
  EXPECT_LT(r.u, 0.5 + 4e-5);
}

TEST(BSplineSurfaceClosestPoint, same_answer_for_a_query_seen_from_every_thread_buffer_state) {
  // The projector's per-thread buffers are reused: answers do not depend on the queries before.
  const BSplineSurface s = bent_surface();
  const SurfaceProjector projector(s);
  const Vec3 q(0.3, 0.4, 1.1);
  const SurfaceClosestPoint first = projector.closest_point(q);
  for (const Vec3& other : {Vec3(5, 5, 5), Vec3(-1, 0.2, 0.3), Vec3(0.5, 0.5, 0.5)}) (void)projector.closest_point(other);
  const SurfaceClosestPoint again = projector.closest_point(q);
  EXPECT_EQ(first.u, again.u);
  EXPECT_EQ(first.v, again.v);
  EXPECT_EQ(first.distance, again.distance);
}

TEST(BSplineSurfaceClosestPoint, offset_points_project_back_to_their_foot) {
  // Given q = S(u0, v0) + delta * n(u0, v0) with |delta| below the curvature radius, the
  // closest point is (u0, v0) at distance |delta|, from the grid search and from refinement.
  const BSplineSurface s = bent_surface();
  const SurfaceProjector projector(s);
  for (int i = 1; i < 12; ++i)
    for (int j = 1; j < 12; ++j) {
      const double u0 = i / 12.0;
      const double v0 = j / 12.0;
      for (double delta : {-0.05, 0.0, 0.02, 0.1}) {
        const Vec3 q = s.evaluate(u0, v0) + delta * s.normal(u0, v0);
        const SurfaceClosestPoint r = projector.closest_point(q);
        EXPECT_NEAR(r.u, u0, 1e-9);
        EXPECT_NEAR(r.v, v0, 1e-9);
        EXPECT_NEAR(r.distance, std::abs(delta), 1e-12);
        const SurfaceClosestPoint rr = refine_closest_point(s, q, u0 + 0.04, v0 - 0.03);
        EXPECT_NEAR(rr.u, u0, 1e-9);
        EXPECT_NEAR(rr.v, v0, 1e-9);
      }
    }
}

TEST(BSplineSurfaceClosestPoint, points_near_a_stretched_surface_project_to_their_foot_and_beat_dense_sampling) {
  // Given a wavy sheet whose parametrization is strongly non-uniform (the control points crowd
  // towards u = 0 and v = 1, so that no span piece is convex for the whole-piece test) and points
  // at small offsets along its normal (as mesh vertices lie near their fitted patch), each projects
  // to its foot at the offset's distance, and no point of a dense sample of the surface is nearer.
  std::vector<Vec3> cp;
  const int n = 9;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = i / (n - 1.0), b = j / (n - 1.0);
      const double x = a * a * a, y = 1 - (1 - b) * (1 - b);
      cp.emplace_back(x, y, 0.15 * std::sin(5 * x) * std::cos(4 * y));
    }
  const BSplineSurface s = BSplineSurface::clamped_uniform(3, n, n, cp);
  const std::vector<Vec3> dense = dense_samples(s, 300, 300);
  const SurfaceProjector projector(s);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uv(0.02, 0.98), offset(-2e-3, 2e-3);
  for (int q = 0; q < 300; ++q) {
    const double u0 = uv(rng), v0 = uv(rng), delta = q % 10 == 0 ? 0.0 : offset(rng);
    const Vec3 query = s.evaluate(u0, v0) + delta * s.normal(u0, v0);
    const SurfaceClosestPoint r = projector.closest_point(query);
    EXPECT_NEAR(r.distance, std::abs(delta), 1e-12) << "query " << q;
    EXPECT_NEAR(r.u, u0, 1e-7) << "query " << q;
    EXPECT_NEAR(r.v, v0, 1e-7) << "query " << q;
    const double brute = nearest_sample_distance(dense, query);
    EXPECT_LE(r.distance, brute + 1e-12) << "query " << q;
  }
}

TEST(BSplineSurfaceClosestPoint, a_point_near_one_sheet_of_a_hairpin_finds_the_nearer_other_sheet) {
  // Given a sheet folded back over itself with a gap g (a hairpin along u: the lower sheet z = 0,
  // the turn at x = 1, the upper sheet z = g back to x = 0) and a query 0.6 g above the lower
  // sheet, Newton from the lower sheet's piece finds it at 0.6 g, but the upper sheet is nearer
  // (0.4 g): the answer is on the upper sheet.
  const double g = 0.01;
  const std::vector<Vec2> profile{{0, 0}, {0.35, 0}, {0.7, 0}, {1.0, 0}, {1.0 + g, 0.5 * g}, {1.0, g}, {0.7, g}, {0.35, g}, {0, g}};
  std::vector<Vec3> cp;
  for (const Vec2& xz : profile)
    for (int j = 0; j < 5; ++j) cp.emplace_back(xz.x(), j / 4.0, xz.y());
  const BSplineSurface s = BSplineSurface::clamped_uniform(3, static_cast<int>(profile.size()), 5, cp);
  const SurfaceProjector projector(s);
  for (const double x : {0.2, 0.4, 0.6}) {
    const Vec3 query(x, 0.5, 0.6 * g);
    const SurfaceClosestPoint r = projector.closest_point(query);
    EXPECT_NEAR(r.distance, 0.4 * g, 1e-9) << "x = " << x;
    EXPECT_NEAR(r.point.z(), g, 1e-9) << "x = " << x;
    EXPECT_GT(r.u, 0.5) << "x = " << x;
  }
}

TEST(BSplineSurfaceClosestPoint, a_wavy_piece_with_several_local_minima_gives_the_global_one) {
  // Given one polynomial piece (degree 7 along u, one knot span) waving up and down one and a half
  // times, queries above it often have several local minima of the distance: Newton from the
  // piece's centre may stop at one that is not the nearest, and the projector must not take it.
  const std::vector<double> wave{0, 0.04, -0.04, 0.04, -0.04, 0.04, -0.04, 0};
  std::vector<Vec3> cp;
  for (std::size_t i = 0; i < wave.size(); ++i)
    for (int j = 0; j < 4; ++j) cp.emplace_back(static_cast<double>(i) / 7.0, j / 3.0, wave[i]);
  const BSplineSurface s(7, 3, clamped_uniform_knots(7, 8), clamped_uniform_knots(3, 4), cp);
  const std::vector<Vec3> dense = dense_samples(s, 400, 20);
  const SurfaceProjector projector(s);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0.0, 1.0), y(0.2, 0.8), z(0.05, 1.0);
  for (int q = 0; q < 400; ++q) {
    const Vec3 query(x(rng), y(rng), z(rng));
    const SurfaceClosestPoint r = projector.closest_point(query);
    const double brute = nearest_sample_distance(dense, query);
    EXPECT_LE(r.distance, brute + 1e-9) << "query " << query.transpose();
  }
}

TEST(BSplineSurfaceClosestPoint, points_beyond_an_edge_land_on_the_edge) {
  const BSplineSurface s = sheet();
  const BSplineCurve edge_u1 = s.boundary_curve(SurfaceBoundary::u_max);
  const BSplineCurve edge_v0 = s.boundary_curve(SurfaceBoundary::v_min);
  for (double t : {0.1, 0.35, 0.6, 0.9}) {
    // Beyond u = 1 (x > 1).
    const Vec3 q(1.4, t, 0.05);
    const SurfaceClosestPoint r = closest_point(s, q);
    EXPECT_EQ(r.u, 1.0);
    const CurveClosestPoint c = closest_point(edge_u1, q);
    EXPECT_NEAR(r.v, c.u, 1e-10);
    EXPECT_NEAR(r.distance, c.distance, 1e-12);
    // Beyond v = 0 (y < 0), found by refinement from far inside too.
    const Vec3 q2(t, -0.7, -0.1);
    const SurfaceClosestPoint r2 = refine_closest_point(s, q2, 0.5, 0.5);
    EXPECT_EQ(r2.v, 0.0);
    const CurveClosestPoint c2 = closest_point(edge_v0, q2);
    EXPECT_NEAR(r2.u, c2.u, 1e-10);
    EXPECT_NEAR(r2.distance, c2.distance, 1e-12);
  }
}

TEST(BSplineSurfaceClosestPoint, points_beyond_a_corner_land_on_the_corner) {
  const BSplineSurface s = sheet();
  const int n = s.n_u() - 1;
  const struct {
    Vec3 query;
    double u, v;
    Vec3 corner;
  } cases[] = {
      {Vec3(-0.5, -0.3, 0.2), 0.0, 0.0, s.control_point(0, 0)},
      {Vec3(1.6, -0.2, -0.3), 1.0, 0.0, s.control_point(n, 0)},
      {Vec3(-0.1, 1.8, 0.0), 0.0, 1.0, s.control_point(0, n)},
      {Vec3(2.0, 2.0, 1.0), 1.0, 1.0, s.control_point(n, n)},
  };
  for (const auto& c : cases) {
    for (const SurfaceClosestPoint& r : {closest_point(s, c.query), refine_closest_point(s, c.query, 0.5, 0.5),
                                         refine_closest_point(s, c.query, 1.0 - c.u, 1.0 - c.v)}) {
      EXPECT_EQ(r.u, c.u);
      EXPECT_EQ(r.v, c.v);
      EXPECT_EQ(r.point, c.corner);
      EXPECT_NEAR(r.distance, (c.query - c.corner).norm(), 1e-15);
    }
  }
}

}  // namespace meshfit
