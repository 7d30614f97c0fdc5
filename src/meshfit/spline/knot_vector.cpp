#include "meshfit/spline/knot_vector.h"

#include <cmath>
#include <sstream>

#include "meshfit/core/error.h"

namespace meshfit {
namespace {

void check_degree(int degree) {
  if (degree < 1 || degree > max_spline_degree) {
    std::ostringstream s;
    s << "B-spline degree " << degree << " is out of range: it must be between 1 and " << max_spline_degree;
    throw InvalidInputError(s.str());
  }
}

void check_count(int degree, int n_control_points) {
  if (n_control_points < degree + 1) {
    std::ostringstream s;
    s << "a B-spline of degree " << degree << " needs at least " << degree + 1 << " control points, got "
      << n_control_points;
    throw InvalidInputError(s.str());
  }
}

}  // namespace

std::vector<double> clamped_uniform_knots(int degree, int n_control_points) {
  check_degree(degree);
  check_count(degree, n_control_points);
  const int p = degree;
  const int n = n_control_points;
  const int n_spans = n - p;
  std::vector<double> knots(static_cast<std::size_t>(n + p + 1));
  for (int i = 0; i <= p; ++i) knots[static_cast<std::size_t>(i)] = 0.0;
  for (int i = 1; i < n_spans; ++i)
    knots[static_cast<std::size_t>(p + i)] = static_cast<double>(i) / static_cast<double>(n_spans);
  for (int i = n; i <= n + p; ++i) knots[static_cast<std::size_t>(i)] = 1.0;
  return knots;
}

void validate_knot_vector(std::span<const double> knots, int degree, int n_control_points) {
  check_degree(degree);
  check_count(degree, n_control_points);
  const std::size_t p = static_cast<std::size_t>(degree);
  const std::size_t n = static_cast<std::size_t>(n_control_points);
  if (knots.size() != n + p + 1) {
    std::ostringstream s;
    s << "knot vector has " << knots.size() << " knots; degree " << degree << " with " << n_control_points
      << " control points needs n + p + 1 = " << n + p + 1;
    throw InvalidInputError(s.str());
  }
  for (std::size_t i = 0; i < knots.size(); ++i) {
    if (!std::isfinite(knots[i])) {
      std::ostringstream s;
      s << "knot " << i << " is not finite (" << knots[i] << ")";
      throw InvalidInputError(s.str());
    }
    if (i > 0 && knots[i] < knots[i - 1]) {
      std::ostringstream s;
      s << "knot vector decreases at index " << i << ": " << knots[i - 1] << " then " << knots[i];
      throw InvalidInputError(s.str());
    }
  }
  if (!(knots[p] < knots[n])) {
    std::ostringstream s;
    s << "knot vector has an empty domain: knots[" << p << "] = knots[" << n << "] = " << knots[p];
    throw InvalidInputError(s.str());
  }
  // Multiplicities: runs of equal knots.
  for (std::size_t first = 0; first < knots.size();) {
    std::size_t last = first;
    while (last + 1 < knots.size() && knots[last + 1] == knots[first]) ++last;
    const std::size_t multiplicity = last - first + 1;
    const bool interior = knots[first] > knots[p] && knots[first] < knots[n];
    const std::size_t limit = interior ? p : p + 1;
    if (multiplicity > limit) {
      std::ostringstream s;
      s << "knot " << knots[first] << " (indices " << first << ".." << last << ") has multiplicity " << multiplicity
        << "; at most " << limit << " is allowed for " << (interior ? "an interior" : "an end") << " knot of degree "
        << degree;
      throw InvalidInputError(s.str());
    }
    first = last + 1;
  }
}

bool is_clamped(std::span<const double> knots, int degree) {
  const std::size_t p = static_cast<std::size_t>(degree);
  const std::size_t m = knots.size();
  for (std::size_t i = 1; i <= p; ++i)
    if (knots[i] != knots[0] || knots[m - 1 - i] != knots[m - 1]) return false;
  return true;
}

std::vector<double> greville_abscissae(std::span<const double> knots, int degree) {
  const std::size_t p = static_cast<std::size_t>(degree);
  const std::size_t n = knots.size() - p - 1;
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (std::size_t k = 1; k <= p; ++k) sum += knots[i + k];
    g[i] = sum / static_cast<double>(degree);
  }
  return g;
}

}  // namespace meshfit
