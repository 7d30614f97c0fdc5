#pragma once
//! \file
//! The local normal equations of the global least squares (patch_fitter.h), one patch or one curve
//! at a time: the data term of its points in the local control points' half band.

#include <cstddef>
#include <memory>

#include "meshfit/core/types.h"
#include "meshfit/fit/patch_fitter.h"
#include "meshfit/spline/uniform_basis.h"

namespace meshfit::detail {

//! Entries per local row of a patch's half band: (k, l) with k - i in 0..p and l - j in -p..p
//! (only l >= j when k == i), at (k - i) (2p + 1) + (l - j + p).
constexpr int half_band_size(int p) { return (p + 1) * (2 * p + 1); }

// Calls f(a, c, e) once for every pair of an n_u by n_v patch's control points a = i n_v + j,
// c = k n_v + l whose supports overlap, with c at or after a in the half band (k = i..i+p, and
// l >= j when k == i), and e the pair's index in the patch's half-band storage ((p + 1) * (2p + 1)
// entries per row).
template <class F>
void for_each_half_band_pair(int n_u, int n_v, int p, F&& f) {
  const int b = 2 * p + 1, half = (p + 1) * b;
  for (int i = 0; i < n_u; ++i)
    for (int j = 0; j < n_v; ++j)
      for (int di = 0; di <= p; ++di)
        for (int dj = di == 0 ? 0 : -p; dj <= p; ++dj) {
          const int k = i + di, l = j + dj;
          if (k >= n_u || l < 0 || l >= n_v) continue;
          f(i * n_v + j, k * n_v + l, static_cast<std::size_t>((i * n_v + j) * half + di * b + (dj + p)));
        }
}

struct CubicMoments;

//! Adds points' products to local systems: an n_u by n_v patch's rows of half_band_size(p)
//! entries (`a`, row a = i * n_v + j) and right-hand sides (`r`), or an n-point curve's n rows of
//! p + 1 entries, the entry (i, i + d) at i (p + 1) + d.
class LocalAssembly {
 public:
  //! The patch's bases along u and v (one object for both when n_u == n_v).
  //! \pre the bases outlive the assembly and have one degree.
  LocalAssembly(const UniformBasis& basis_u, const UniformBasis& basis_v);
  ~LocalAssembly();
  //! The patch points [begin, end) of `points`.
  void add_patch_points(const FitPoints& points, std::size_t begin, std::size_t end, double* a, Vec3* r) const;
  //! The points of curve c, whose count is basis_u's.
  void add_curve_points(const FitPoints& points, std::size_t c, double* a, Vec3* r) const;

 private:
  const UniformBasis &basis_u_, &basis_v_;
  std::unique_ptr<const CubicMoments> moments_u_, moments_v_;  //!< for a cubic basis (v: only when it is another basis)
};

}  // namespace meshfit::detail
