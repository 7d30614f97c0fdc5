#pragma once
//! \file
//! The thin-plate energy of a patch of the clamped uniform cubic (or other degree) basis, by exact
//! Gauss-Legendre quadrature: the fairness term of the global least squares (patch_fitter.h).

#include <array>
#include <vector>

namespace meshfit {

//! 1D Gram matrices of the clamped uniform basis: gram[d][i * n + k] = integral over [0,1] of
//! N_i^(d) N_k^(d), d = 0, 1, 2 (dense n by n, zero outside |i - k| <= degree).
std::array<std::vector<double>, 3> basis_gram_matrices(int degree, int n);

namespace detail {

//! E_tp = integral over [0,1]^2 of |S_uu|^2 + 2 |S_uv|^2 + |S_vv|^2 as a quadratic form in a
//! patch's n_u x n_v control points (the same for every patch of that size): K_(ij)(kl) =
//! G2u_ik G0v_jl + 2 G1u_ik G1v_jl + G0u_ik G2v_jl (Gu the Gram matrices of n_u, Gv of n_v), in
//! the half-band storage of for_each_half_band_pair.
std::vector<double> thin_plate_band(int degree, int n_u, int n_v);

}  // namespace detail
}  // namespace meshfit
