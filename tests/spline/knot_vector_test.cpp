// Clamped uniform knot vectors, validation messages, Greville abscissae.

#include "meshfit/spline/knot_vector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "meshfit/core/error.h"

namespace meshfit {
namespace {

// Runs f, expects InvalidInputError whose message contains `needle`.
template <class F>
void expect_invalid(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InvalidInputError (expected one mentioning '" << needle << "')";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(KnotVector, clamped_uniform_is_valid_clamped_and_uniform) {
  for (int p = 1; p <= 5; ++p) {
    for (int n = p + 1; n <= p + 12; ++n) {
      SCOPED_TRACE("p = " + std::to_string(p) + ", n = " + std::to_string(n));
      const std::vector<double> k = clamped_uniform_knots(p, n);
      ASSERT_EQ(k.size(), static_cast<std::size_t>(n + p + 1));
      EXPECT_NO_THROW(validate_knot_vector(k, p, n));
      EXPECT_TRUE(is_clamped(k, p));
      EXPECT_EQ(k.front(), 0.0);
      EXPECT_EQ(k.back(), 1.0);
      // Interior spacing is 1 / (n - p).
      const double h = 1.0 / (n - p);
      for (int i = p; i < n; ++i) EXPECT_NEAR(k[i + 1] - k[i], h, 1e-15);
    }
  }
}

TEST(KnotVector, clamped_uniform_rejects_bad_arguments) {
  expect_invalid([] { clamped_uniform_knots(0, 4); }, "degree 0");
  expect_invalid([] { clamped_uniform_knots(max_spline_degree + 1, 40); }, "out of range");
  expect_invalid([] { clamped_uniform_knots(3, 3); }, "at least 4 control points");
}

TEST(KnotVector, validation_names_the_violation) {
  const int p = 3;
  std::vector<double> k = clamped_uniform_knots(p, 6);  // 10 knots
  expect_invalid([&] { validate_knot_vector(k, p, 7); }, "needs n + p + 1 = 11");

  std::vector<double> decreasing = k;
  decreasing[5] = 0.1;  // after knots[4] = 1/3
  expect_invalid([&] { validate_knot_vector(decreasing, p, 6); }, "decreases at index 5");

  std::vector<double> nan = k;
  nan[4] = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { validate_knot_vector(nan, p, 6); }, "knot 4 is not finite");

  // An interior knot of multiplicity p + 1 would break the curve apart.
  const std::vector<double> too_many = {0, 0, 0, 0, 0.5, 0.5, 0.5, 0.5, 1, 1, 1, 1};
  expect_invalid([&] { validate_knot_vector(too_many, p, 8); }, "multiplicity 4");
  // Multiplicity p inside is fine (C0 there).
  const std::vector<double> c0 = {0, 0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1, 1};
  EXPECT_NO_THROW(validate_knot_vector(c0, p, 7));

  const std::vector<double> ends_too_many = {0, 0, 0, 0, 0, 0.5, 1, 1, 1, 1};
  expect_invalid([&] { validate_knot_vector(ends_too_many, p, 6); }, "end knot");

  const std::vector<double> empty_domain(10, 0.25);
  expect_invalid([&] { validate_knot_vector(empty_domain, p, 6); }, "empty domain");
}

TEST(KnotVector, is_clamped_detects_unclamped_ends) {
  const std::vector<double> unclamped = {0, 1, 2, 3, 4, 5, 6, 7};  // p = 3, n = 4
  EXPECT_NO_THROW(validate_knot_vector(unclamped, 3, 4));
  EXPECT_FALSE(is_clamped(unclamped, 3));
}

TEST(KnotVector, greville_abscissae_span_the_domain_increasingly) {
  for (int p = 1; p <= 5; ++p) {
    const int n = p + 6;
    const std::vector<double> g = greville_abscissae(clamped_uniform_knots(p, n), p);
    ASSERT_EQ(g.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(g.front(), 0.0);
    EXPECT_EQ(g.back(), 1.0);
    for (std::size_t i = 1; i < g.size(); ++i) EXPECT_LT(g[i - 1], g[i]);
  }
}

}  // namespace meshfit
