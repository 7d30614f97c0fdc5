#pragma once
//! \file
//! Knot vectors of B-splines: the clamped (end-point interpolating) uniform knot vector used
//! for fitting, validation with clear messages, and Greville abscissae.
//! \cite Piegl and Tiller, The NURBS Book, 2nd ed., §2.2.

#include <span>
#include <vector>

namespace meshfit {

//! Highest degree the basis routines accept (they use fixed-size stack buffers).
inline constexpr int max_spline_degree = 15;

//! Clamped uniform knot vector on [0,1] for `degree` p and n = `n_control_points`:
//! p + 1 zeros, the n - p - 1 interior knots i / (n - p), p + 1 ones.
//! knots.size() == n + p + 1.
//! \throw InvalidInputError when p < 1, p > max_spline_degree or n < p + 1.
std::vector<double> clamped_uniform_knots(int degree, int n_control_points);

//! Checks that `knots` is a valid knot vector of degree p for n control points:
//! size n + p + 1, finite, non-decreasing, non-empty domain [knots[p], knots[n]],
//! no knot of multiplicity above p + 1 and no interior knot (inside the domain) above p.
//! \throw InvalidInputError naming the first violation (index and values).
void validate_knot_vector(std::span<const double> knots, int degree, int n_control_points);

//! True when the first p + 1 knots are equal and so are the last p + 1 (end-point interpolating).
//! \pre knots.size() >= 2 * (degree + 1)
bool is_clamped(std::span<const double> knots, int degree);

//! Greville abscissae g_i = (knots[i+1] + ... + knots[i+p]) / p, i = 0..n-1: the parameters
//! "under" the control points. A curve with control points f(g_i) reproduces any linear f.
//! result.size() == n == knots.size() - p - 1.
std::vector<double> greville_abscissae(std::span<const double> knots, int degree);

}  // namespace meshfit
