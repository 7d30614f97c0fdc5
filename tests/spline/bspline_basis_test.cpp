// Basis functions: span search, partition of unity, agreement with the Cox-de Boor recursion,
// derivatives against finite differences, degrees 1..5.

#include "meshfit/spline/basis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "meshfit/spline/knot_vector.h"

namespace meshfit {
namespace {

struct KnotCase {
  std::string name;
  int degree;
  std::vector<double> knots;
  int n() const { return static_cast<int>(knots.size()) - degree - 1; }
};

// Uniform clamped vectors and non-uniform ones with repeated interior knots, degrees 1..5.
std::vector<KnotCase> knot_cases() {
  std::vector<KnotCase> cases;
  for (int p = 1; p <= 5; ++p) {
    cases.push_back({"uniform p" + std::to_string(p), p, clamped_uniform_knots(p, p + 7)});
    // Interior knots repeated as far as the degree allows (multiplicity p makes the curve C0).
    std::vector<double> k(static_cast<std::size_t>(p + 1), 0.0);
    for (double t : {0.05, 0.3, 0.62, 0.9}) k.push_back(t);
    if (p >= 2) k.push_back(0.3);
    if (p >= 3) k.insert(k.end(), 2, 0.62);
    std::sort(k.begin(), k.end());
    k.insert(k.end(), static_cast<std::size_t>(p + 1), 1.0);
    validate_knot_vector(k, p, static_cast<int>(k.size()) - p - 1);
    cases.push_back({"nonuniform p" + std::to_string(p), p, k});
  }
  return cases;
}

// Parameters to test: a regular sweep, the ends, and every knot.
std::vector<double> parameters(const KnotCase& c) {
  std::vector<double> u;
  for (int i = 0; i <= 1000; ++i) u.push_back(i / 1000.0);
  u.insert(u.end(), c.knots.begin(), c.knots.end());
  return u;
}

// Cox-de Boor recursion, the definition, with 0/0 = 0 and the last span closed at the end.
double cox_de_boor(const std::vector<double>& k, int i, int p, double u) {
  if (p == 0) {
    const double end = k.back();
    if (u == end) {
      // Right-continuous except at the domain end, where the last non-empty span owns u.
      std::size_t last = k.size() - 1;
      while (k[last - 1] == end) --last;
      return static_cast<std::size_t>(i) == last - 1 ? 1.0 : 0.0;
    }
    return k[i] <= u && u < k[i + 1] ? 1.0 : 0.0;
  }
  double value = 0.0;
  const double d1 = k[i + p] - k[i];
  const double d2 = k[i + p + 1] - k[i + 1];
  if (d1 > 0) value += (u - k[i]) / d1 * cox_de_boor(k, i, p - 1, u);
  if (d2 > 0) value += (k[i + p + 1] - u) / d2 * cox_de_boor(k, i + 1, p - 1, u);
  return value;
}

}  // namespace

TEST(BSplineBasis, find_span_brackets_u_and_handles_the_ends) {
  for (const KnotCase& c : knot_cases()) {
    SCOPED_TRACE(c.name);
    const int p = c.degree;
    const int n = c.n();
    EXPECT_EQ(find_span(c.knots, p, 0.0), p);
    EXPECT_EQ(find_span(c.knots, p, 1.0), n - 1);
    EXPECT_EQ(find_span(c.knots, p, -0.5), p);
    EXPECT_EQ(find_span(c.knots, p, 1.5), n - 1);
    for (double u : parameters(c)) {
      const int span = find_span(c.knots, p, u);
      ASSERT_GE(span, p);
      ASSERT_LE(span, n - 1);
      EXPECT_LT(c.knots[span], c.knots[span + 1]) << "empty span at u = " << u;
      EXPECT_LE(c.knots[span], u);
      if (u < 1.0) { EXPECT_LT(u, c.knots[span + 1]) << "u = " << u; }
    }
  }
}

TEST(BSplineBasis, partition_of_unity_and_non_negativity) {
  for (const KnotCase& c : knot_cases()) {
    SCOPED_TRACE(c.name);
    const int p = c.degree;
    std::vector<double> values(static_cast<std::size_t>(p + 1));
    for (double u : parameters(c)) {
      basis_functions(c.knots, p, find_span(c.knots, p, u), u, values);
      double sum = 0.0;
      for (double v : values) {
        EXPECT_GE(v, 0.0) << "u = " << u;
        sum += v;
      }
      EXPECT_NEAR(sum, 1.0, 1e-14) << "u = " << u;
    }
  }
}

TEST(BSplineBasis, clamped_ends_give_exact_unit_vectors) {
  for (const KnotCase& c : knot_cases()) {
    SCOPED_TRACE(c.name);
    const int p = c.degree;
    std::vector<double> values(static_cast<std::size_t>(p + 1));
    std::vector<double> ders(static_cast<std::size_t>(2 * (p + 1)));
    for (double u : {0.0, 1.0}) {
      const int span = find_span(c.knots, p, u);
      basis_functions(c.knots, p, span, u, values);
      basis_derivatives(c.knots, p, span, u, 1, ders);
      const int one = u == 0.0 ? 0 : p;
      for (int j = 0; j <= p; ++j) {
        EXPECT_EQ(values[j], j == one ? 1.0 : 0.0) << "u = " << u << ", j = " << j;
        EXPECT_EQ(ders[j], values[j]);
      }
    }
  }
}

TEST(BSplineBasis, matches_cox_de_boor_recursion) {
  for (const KnotCase& c : knot_cases()) {
    SCOPED_TRACE(c.name);
    const int p = c.degree;
    std::vector<double> values(static_cast<std::size_t>(p + 1));
    for (double u : parameters(c)) {
      const int span = find_span(c.knots, p, u);
      basis_functions(c.knots, p, span, u, values);
      for (int i = 0; i < c.n(); ++i) {
        const double expected = cox_de_boor(c.knots, i, p, u);
        const int j = i - (span - p);
        const double got = j >= 0 && j <= p ? values[j] : 0.0;
        EXPECT_NEAR(got, expected, 1e-14) << "u = " << u << ", i = " << i;
      }
    }
  }
}

TEST(BSplineBasis, derivatives_match_central_differences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double h = 1e-6;
  for (const KnotCase& c : knot_cases()) {
    SCOPED_TRACE(c.name);
    const int p = c.degree;
    const int order = p + 1;  // includes one order above p, which must be zero
    const int stride = p + 1;
    std::vector<double> d(static_cast<std::size_t>((order + 1) * stride));
    std::vector<double> d_plus(d.size());
    std::vector<double> d_minus(d.size());
    std::vector<double> values(static_cast<std::size_t>(stride));
    int tested = 0;
    while (tested < 200) {
      const double u = uniform(rng);
      // Central differences need u and u +- h inside one span.
      const int span = find_span(c.knots, p, u);
      if (u - h <= c.knots[span] + h || u + h >= c.knots[span + 1] - h) continue;
      ++tested;
      basis_derivatives(c.knots, p, span, u, order, d);
      basis_derivatives(c.knots, p, span, u + h, order, d_plus);
      basis_derivatives(c.knots, p, span, u - h, order, d_minus);
      basis_functions(c.knots, p, span, u, values);
      for (int j = 0; j <= p; ++j) EXPECT_EQ(d[j], values[j]);  // the same recurrence, bitwise
      for (int k = 1; k <= p; ++k) {
        double scale = 1.0;
        for (int j = 0; j <= p; ++j) scale = std::max(scale, std::abs(d[k * stride + j]));
        for (int j = 0; j <= p; ++j) {
          const double fd = (d_plus[(k - 1) * stride + j] - d_minus[(k - 1) * stride + j]) / (2 * h);
          EXPECT_NEAR(d[k * stride + j], fd, 1e-6 * scale) << "u = " << u << ", k = " << k << ", j = " << j;
        }
      }
      // The derivatives of each order sum to zero (derivative of the partition of unity).
      for (int k = 1; k <= p; ++k) {
        double sum = 0.0;
        double scale = 1.0;
        for (int j = 0; j <= p; ++j) {
          sum += d[k * stride + j];
          scale = std::max(scale, std::abs(d[k * stride + j]));
        }
        EXPECT_NEAR(sum, 0.0, 1e-12 * scale);
      }
      for (int j = 0; j <= p; ++j) EXPECT_EQ(d[order * stride + j], 0.0);
    }
  }
}

}  // namespace meshfit
