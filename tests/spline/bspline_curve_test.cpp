// B-spline curves: end-point interpolation, exact reproduction of polynomials of the degree,
// derivatives against finite differences, closest point.

#include "meshfit/spline/bspline_curve.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "meshfit/core/error.h"
#include "meshfit/spline/basis.h"
#include "meshfit/spline/knot_vector.h"

namespace meshfit {
namespace {

// A polynomial curve of degree p: coefficient k of each coordinate multiplies u^k.
struct PolynomialCurve {
  std::vector<Vec3> coefficients;
  int degree() const { return static_cast<int>(coefficients.size()) - 1; }
  // d^order/du^order at u.
  Vec3 derivative(double u, int order) const {
    Vec3 sum = Vec3::Zero();
    for (int k = order; k <= degree(); ++k) {
      double falling = 1.0;
      for (int m = 0; m < order; ++m) falling *= k - m;
      sum += falling * std::pow(u, k - order) * coefficients[k];
    }
    return sum;
  }
};

// Blossom of the polynomial at (t_1..t_p): sum_k c_k e_k(t) / binomial(p, k), with e_k the
// elementary symmetric polynomials. Control point i is the blossom at knots i+1..i+p.
Vec3 blossom(const PolynomialCurve& f, int p, const double* t) {
  std::vector<double> e(static_cast<std::size_t>(p + 1), 0.0);
  e[0] = 1.0;
  for (int m = 0; m < p; ++m)
    for (int k = m + 1; k >= 1; --k) e[k] += t[m] * e[k - 1];
  Vec3 sum = Vec3::Zero();
  double binomial = 1.0;  // binomial(p, k)
  for (int k = 0; k <= f.degree(); ++k) {
    sum += e[k] / binomial * f.coefficients[k];
    binomial = binomial * (p - k) / (k + 1);
  }
  return sum;
}

PolynomialCurve random_polynomial(int degree, std::mt19937& rng) {
  std::uniform_real_distribution<double> c(-2.0, 2.0);
  PolynomialCurve f;
  for (int k = 0; k <= degree; ++k) f.coefficients.push_back(Vec3(c(rng), c(rng), c(rng)));
  return f;
}

std::vector<double> nonuniform_knots(int p) {
  std::vector<double> k(static_cast<std::size_t>(p + 1), 0.0);
  for (double t : {0.1, 0.35, 0.8}) k.push_back(t);
  if (p >= 2) k.insert(k.begin() + p + 3, 0.35);  // a double knot where the degree allows it
  k.insert(k.end(), static_cast<std::size_t>(p + 1), 1.0);
  return k;
}

// A planar S-shaped curve with a loop-free, curved shape for closest-point tests.
BSplineCurve wavy_curve() {
  std::vector<Vec3> cp;
  for (int i = 0; i < 9; ++i) cp.emplace_back(i * 0.25, std::sin(i * 0.9), 0.1 * i * i / 16.0);
  return BSplineCurve::clamped_uniform(3, cp);
}

}  // namespace

TEST(BSplineCurve, end_points_are_the_end_control_points) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> c(-1.0, 1.0);
  for (int p = 1; p <= 5; ++p) {
    std::vector<Vec3> cp;
    for (int i = 0; i < p + 4; ++i) cp.emplace_back(c(rng), c(rng), c(rng));
    const BSplineCurve curve = BSplineCurve::clamped_uniform(p, cp);
    EXPECT_EQ(curve.evaluate(0.0), cp.front());
    EXPECT_EQ(curve.evaluate(1.0), cp.back());
    // Outside the domain the parameter is clamped.
    EXPECT_EQ(curve.evaluate(-3.0), cp.front());
    EXPECT_EQ(curve.evaluate(7.0), cp.back());
  }
}

TEST(BSplineCurve, greville_control_points_reproduce_a_linear_function) {
  for (int p = 1; p <= 5; ++p) {
    for (const std::vector<double>& knots : {clamped_uniform_knots(p, p + 5), nonuniform_knots(p)}) {
      std::vector<Vec3> cp;
      for (double g : greville_abscissae(knots, p)) cp.emplace_back(g, 2.0 * g - 1.0, 0.5);
      const BSplineCurve curve(p, knots, cp);
      for (int i = 0; i <= 200; ++i) {
        const double u = i / 200.0;
        EXPECT_LT((curve.evaluate(u) - Vec3(u, 2.0 * u - 1.0, 0.5)).norm(), 1e-15) << "p = " << p << ", u = " << u;
      }
    }
  }
}

TEST(BSplineCurve, blossom_control_points_reproduce_polynomials_of_the_degree) {
  std::mt19937 rng(2);
  for (int p = 1; p <= 5; ++p) {
    for (const std::vector<double>& knots : {clamped_uniform_knots(p, p + 6), nonuniform_knots(p)}) {
      SCOPED_TRACE("p = " + std::to_string(p));
      const PolynomialCurve f = random_polynomial(p, rng);
      const int n = static_cast<int>(knots.size()) - p - 1;
      std::vector<Vec3> cp;
      for (int i = 0; i < n; ++i) cp.push_back(blossom(f, p, &knots[static_cast<std::size_t>(i + 1)]));
      const BSplineCurve curve(p, knots, cp);
      std::vector<Vec3> d(static_cast<std::size_t>(p + 2));
      for (int i = 0; i <= 300; ++i) {
        const double u = i / 300.0;
        EXPECT_LT((curve.evaluate(u) - f.derivative(u, 0)).norm(), 1e-13) << "u = " << u;
        // Every derivative up to p is the polynomial's, and order p + 1 vanishes.
        curve.evaluate_derivatives(u, p + 1, d);
        for (int k = 0; k <= p; ++k) {
          const Vec3 expected = f.derivative(u, k);
          EXPECT_LT((d[k] - expected).norm(), 1e-10 * (1.0 + expected.norm())) << "u = " << u << ", k = " << k;
        }
        EXPECT_EQ(d[p + 1], Vec3::Zero());
      }
    }
  }
}

TEST(BSplineCurve, least_squares_fit_reproduces_a_cubic) {
  // Given samples of a cubic, when fitted by least squares on a clamped uniform cubic basis,
  // then the curve is that cubic everywhere, not only at the samples.
  std::mt19937 rng(3);
  const PolynomialCurve f = random_polynomial(3, rng);
  const int p = 3;
  const int n = 8;
  const std::vector<double> knots = clamped_uniform_knots(p, n);
  const int m = 200;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, n);
  Eigen::MatrixXd b(m, 3);
  std::vector<double> values(p + 1);
  for (int r = 0; r < m; ++r) {
    const double u = (r + 0.5) / m;
    const int span = find_span(knots, p, u);
    basis_functions(knots, p, span, u, values);
    for (int j = 0; j <= p; ++j) a(r, span - p + j) = values[j];
    b.row(r) = f.derivative(u, 0).transpose();
  }
  const Eigen::MatrixXd x = a.colPivHouseholderQr().solve(b);
  std::vector<Vec3> cp;
  for (int i = 0; i < n; ++i) cp.push_back(x.row(i).transpose());
  const BSplineCurve curve = BSplineCurve::clamped_uniform(p, cp);
  double max_error = 0.0;
  for (int i = 0; i <= 1000; ++i) max_error = std::max(max_error, (curve.evaluate(i / 1000.0) - f.derivative(i / 1000.0, 0)).norm());
  EXPECT_LT(max_error, 1e-10);
}

TEST(BSplineCurve, derivatives_match_central_differences) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> c(-1.0, 1.0);
  const double h = 1e-6;
  for (int p = 1; p <= 5; ++p) {
    std::vector<Vec3> cp;
    for (int i = 0; i < p + 5; ++i) cp.emplace_back(c(rng), c(rng), c(rng));
    const BSplineCurve curve = BSplineCurve::clamped_uniform(p, cp);
    std::vector<Vec3> d(3), dp(3), dm(3);
    for (int i = 0; i < 100; ++i) {
      const double u = 0.013 + i * 0.0097;  // avoids the knots i / 5
      curve.evaluate_derivatives(u, 2, d);
      curve.evaluate_derivatives(u + h, 2, dp);
      curve.evaluate_derivatives(u - h, 2, dm);
      EXPECT_LT((d[0] - curve.evaluate(u)).norm(), 1e-14);
      EXPECT_LT((d[1] - (dp[0] - dm[0]) / (2 * h)).norm(), 1e-6 * (1 + d[1].norm())) << "p = " << p << ", u = " << u;
      if (p >= 2) { EXPECT_LT((d[2] - (dp[1] - dm[1]) / (2 * h)).norm(), 1e-6 * (1 + d[2].norm())) << "p = " << p; }
    }
  }
}

TEST(BSplineCurve, constructor_rejects_inconsistent_input) {
  const std::vector<Vec3> four(4, Vec3::Zero());
  EXPECT_THROW(BSplineCurve(3, clamped_uniform_knots(3, 5), four), InvalidInputError);
  EXPECT_THROW(BSplineCurve(3, {0, 1, 2, 3, 4, 5, 6, 7}, four), InvalidInputError);  // not clamped
  std::vector<Vec3> bad = four;
  bad[2].y() = std::nan("");
  EXPECT_THROW(BSplineCurve::clamped_uniform(3, bad), InvalidInputError);
  EXPECT_THROW(BSplineCurve::clamped_uniform(3, {Vec3::Zero(), Vec3::Zero()}), InvalidInputError);
}

TEST(BSplineCurveClosestPoint, residual_is_orthogonal_and_beats_dense_sampling) {
  const BSplineCurve curve = wavy_curve();
  std::vector<Vec3> dense;
  const int n_dense = 20000;
  for (int i = 0; i <= n_dense; ++i) dense.push_back(curve.evaluate(static_cast<double>(i) / n_dense));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-0.2, 2.2), y(-1.5, 1.5), z(-0.5, 0.8);
  std::vector<Vec3> d(2);
  for (int q = 0; q < 300; ++q) {
    const Vec3 query(x(rng), y(rng), z(rng));
    const CurveClosestPoint r = closest_point(curve, query);
    double brute = std::numeric_limits<double>::infinity();
    for (const Vec3& s : dense) brute = std::min(brute, (s - query).norm());
    // Then: no dense sample is nearer, and the reported point and distance are consistent.
    EXPECT_LE(r.distance, brute + 1e-12) << "query " << query.transpose();
    EXPECT_EQ(r.point, curve.evaluate(r.u));
    EXPECT_NEAR(r.distance, (query - r.point).norm(), 1e-15);
    ASSERT_GE(r.u, 0.0);
    ASSERT_LE(r.u, 1.0);
    curve.evaluate_derivatives(r.u, 1, d);
    const double g = (query - r.point).dot(d[1]);
    if (r.u > 0.0 && r.u < 1.0) {
      EXPECT_LT(std::abs(g), 1e-10 * d[1].norm() * (1 + r.distance));
    } else if (r.u == 0.0) {
      EXPECT_LE(g, 1e-12);  // the nearest point is past the start
    } else {
      EXPECT_GE(g, -1e-12);
    }
  }
}

TEST(BSplineCurveClosestPoint, points_beyond_the_ends_clamp_to_the_ends) {
  const BSplineCurve curve = wavy_curve();
  const Vec3 before = curve.control_points().front() + Vec3(-1.0, -0.1, 0.0);
  const Vec3 after = curve.control_points().back() + Vec3(1.0, 0.2, 0.1);
  const CurveClosestPoint a = closest_point(curve, before);
  const CurveClosestPoint b = closest_point(curve, after);
  EXPECT_EQ(a.u, 0.0);
  EXPECT_EQ(a.point, curve.control_points().front());
  EXPECT_EQ(b.u, 1.0);
  EXPECT_EQ(b.point, curve.control_points().back());
}

TEST(BSplineCurveClosestPoint, refine_recovers_the_foot_of_an_offset_point) {
  // Given a point pushed off the curve along its normal in the curve's plane (z-free part),
  // when refined from a nearby parameter, then the foot is found again.
  std::vector<Vec3> cp;
  for (int i = 0; i < 7; ++i) cp.emplace_back(i / 6.0, 0.3 * std::sin(i * 1.1), 0.0);
  const BSplineCurve curve = BSplineCurve::clamped_uniform(3, cp);
  std::vector<Vec3> d(2);
  for (int i = 1; i < 50; ++i) {
    const double u0 = i / 50.0;
    curve.evaluate_derivatives(u0, 1, d);
    const Vec3 normal = Vec3(-d[1].y(), d[1].x(), 0.0).normalized();
    const Vec3 query = d[0] + 0.01 * normal;
    const CurveClosestPoint r = refine_closest_point(curve, query, u0 + 0.03);
    EXPECT_NEAR(r.u, u0, 1e-10);
    EXPECT_NEAR(r.distance, 0.01, 1e-12);
  }
}

}  // namespace meshfit
