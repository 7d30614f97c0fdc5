#include "meshfit/spline/basis.h"

#include <algorithm>
#include <array>

#include "meshfit/core/assert.h"

namespace meshfit {
namespace {

constexpr int buffer_size = max_spline_degree + 1;

// Where u sits on a knot of multiplicity >= p at the start (end) of the span, the only
// non-zero function is the first (last) one. The recurrences give 1 only up to rounding.
// Returns -1 when u is not such a point, else the index j of the function that is 1.
int unit_basis_index(std::span<const double> knots, int p, int span, double u) {
  if (u == knots[span] && knots[span - p + 1] == u) return 0;
  if (u == knots[span + 1] && knots[span + p] == u) return p;
  return -1;
}

}  // namespace

int find_span(std::span<const double> knots, int degree, double u) {
  const int n = static_cast<int>(knots.size()) - degree - 1;
  MESHFIT_ASSERT(n >= degree + 1, "knot vector too short for degree " << degree);
  if (!(u < knots[n])) {
    int i = n - 1;
    while (knots[i] == knots[n]) --i;
    return i;
  }
  // First knot after u among knots[p+1..n]; u < knots[n] so it exists.
  const auto first = knots.begin() + degree + 1;
  const auto last = knots.begin() + n + 1;
  return static_cast<int>(std::upper_bound(first, last, u) - knots.begin()) - 1;
}

namespace {

// The algorithms with the degree known at compile time (Fixed > 0) or at run time (Fixed == 0):
// the common degrees get fully unrolled loops.
template <int Fixed>
void basis_functions_impl(std::span<const double> knots, int degree, int span, double u, std::span<double> values) {
  const int p = Fixed > 0 ? Fixed : degree;
  MESHFIT_ASSERT(p >= 1 && p <= max_spline_degree, "degree " << p);
  MESHFIT_ASSERT(static_cast<int>(values.size()) >= p + 1, "basis buffer too small");
  MESHFIT_ASSERT(span >= p && span <= static_cast<int>(knots.size()) - p - 2, "span " << span);

  if (const int unit = unit_basis_index(knots, p, span, u); unit >= 0) {
    std::fill(values.begin(), values.begin() + p + 1, 0.0);
    values[unit] = 1.0;
    return;
  }
  std::array<double, buffer_size> left;
  std::array<double, buffer_size> right;
  values[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = values[r] / (right[r + 1] + left[j - r]);
      values[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    values[j] = saved;
  }
}

template <int Fixed>
void basis_derivatives_impl(std::span<const double> knots, int degree, int span, double u, int order,
                            std::span<double> derivatives) {
  const int p = Fixed > 0 ? Fixed : degree;
  const int stride = p + 1;
  MESHFIT_ASSERT(p >= 1 && p <= max_spline_degree, "degree " << p);
  MESHFIT_ASSERT(order >= 0, "derivative order " << order);
  MESHFIT_ASSERT(static_cast<int>(derivatives.size()) >= (order + 1) * stride, "derivative buffer too small");

  // Basis functions of all degrees 0..p and knot differences in one table (A2.3):
  // upper triangle ndu[r][j] = N_{span-j+r, j}(u), lower triangle ndu[j][r] = knot differences.
  std::array<std::array<double, buffer_size>, buffer_size> ndu;
  std::array<double, buffer_size> left;
  std::array<double, buffer_size> right;
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  const int unit = unit_basis_index(knots, p, span, u);
  for (int j = 0; j <= p; ++j) derivatives[j] = unit < 0 ? ndu[j][p] : (j == unit ? 1.0 : 0.0);

  const int top = std::min(order, p);
  // Derivatives of N_{span-p+r, p} from the two rows of coefficients a (A2.3).
  std::array<std::array<double, buffer_size>, 2> a;
  for (int r = 0; r <= p; ++r) {
    int s1 = 0;
    int s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= top; ++k) {
      double d = 0.0;
      const int rk = r - k;
      const int pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = r - 1 <= pk ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      derivatives[k * stride + r] = d;
      std::swap(s1, s2);
    }
  }
  // Multiply by p! / (p - k)!.
  double factor = p;
  for (int k = 1; k <= top; ++k) {
    for (int j = 0; j <= p; ++j) derivatives[k * stride + j] *= factor;
    factor *= p - k;
  }
  for (int k = top + 1; k <= order; ++k)
    for (int j = 0; j <= p; ++j) derivatives[k * stride + j] = 0.0;
}

}  // namespace

void basis_functions(std::span<const double> knots, int degree, int span, double u, std::span<double> values) {
  switch (degree) {
    case 1: return basis_functions_impl<1>(knots, degree, span, u, values);
    case 2: return basis_functions_impl<2>(knots, degree, span, u, values);
    case 3: return basis_functions_impl<3>(knots, degree, span, u, values);
    case 4: return basis_functions_impl<4>(knots, degree, span, u, values);
    case 5: return basis_functions_impl<5>(knots, degree, span, u, values);
    default: return basis_functions_impl<0>(knots, degree, span, u, values);
  }
}

void basis_derivatives(std::span<const double> knots, int degree, int span, double u, int order,
                       std::span<double> derivatives) {
  switch (degree) {
    case 1: return basis_derivatives_impl<1>(knots, degree, span, u, order, derivatives);
    case 2: return basis_derivatives_impl<2>(knots, degree, span, u, order, derivatives);
    case 3: return basis_derivatives_impl<3>(knots, degree, span, u, order, derivatives);
    case 4: return basis_derivatives_impl<4>(knots, degree, span, u, order, derivatives);
    case 5: return basis_derivatives_impl<5>(knots, degree, span, u, order, derivatives);
    default: return basis_derivatives_impl<0>(knots, degree, span, u, order, derivatives);
  }
}

}  // namespace meshfit
