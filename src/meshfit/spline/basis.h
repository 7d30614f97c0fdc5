#pragma once
//! \file
//! B-spline basis functions and their derivatives (NURBS Book algorithms A2.1-A2.3).
//! The hot paths allocate nothing: callers provide the output buffers, work arrays live on
//! the stack (degree <= max_spline_degree).
//! \cite Piegl and Tiller, The NURBS Book, 2nd ed., §2.5.

#include <span>

#include "meshfit/spline/knot_vector.h"

namespace meshfit {

//! Index i of the knot span [knots[i], knots[i+1]) that holds u, found by binary search, with
//! p <= i <= n - 1 (n = knots.size() - p - 1) and knots[i] < knots[i+1].
//! u at or past the end of the domain, knots[n], gives the last non-empty span (so u = 1 works
//! on [0,1]); u before the domain start gives the first span; NaN gives the last span.
//! \pre knots is valid for the degree (validate_knot_vector).
int find_span(std::span<const double> knots, int degree, double u);

//! values[j] = N_{span-p+j, p}(u), j = 0..p: the p + 1 basis functions non-zero on the span
//! (A2.2). They are non-negative and sum to 1 for u in the span. Where a knot of multiplicity
//! >= p makes one function 1 (the ends of a clamped vector), the result is exactly that unit
//! vector, so end points and boundary curves are reproduced bitwise.
//! \pre span == find_span(knots, degree, u) (or u in that span's closure),
//!      values.size() >= p + 1, 1 <= p <= max_spline_degree.
void basis_functions(std::span<const double> knots, int degree, int span, double u, std::span<double> values);

//! derivatives[k * (p + 1) + j] = d^k/du^k N_{span-p+j, p}(u), k = 0..order, j = 0..p (A2.3):
//! row-major, (order + 1) by (p + 1); row 0 equals basis_functions, rows k > p are zero.
//! \pre as basis_functions, order >= 0, derivatives.size() >= (order + 1) * (p + 1).
void basis_derivatives(std::span<const double> knots, int degree, int span, double u, int order,
                       std::span<double> derivatives);

}  // namespace meshfit
