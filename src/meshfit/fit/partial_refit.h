#pragma once
//! \file
//! The partial refit behind fit_layout's `previous`: after an edit, only the patches that changed
//! since the previous fit are fitted again, the curves they share with unchanged patches held at those
//! patches' control points (fit_patches with FixedCurves, so C0 stays exact), and only the vertices
//! of changed patches and on their boundaries are projected again.
//!
//! A patch of the new quad layout is unchanged when a patch of the previous fit has the same 4 side
//! chains (their vertices' positions bitwise, in order, from the same corner) and the same faces
//! (the multiset of their vertices' positions, bitwise): then its fit depended on nothing else than
//! its boundary control points, which stay. The changed patches are those without such a match,
//! grown by the patches around any vertex where changed patches meet only at that vertex (so that
//! their faces form a manifold sub mesh).

#include <optional>
#include <vector>

#include "meshfit/fit/deviation.h"
#include "meshfit/fit/fit_patches.h"

namespace meshfit {

struct LayoutFit;

struct PartialRefit {
  //! The whole network on the new FitInput (unchanged patches' surfaces copied bitwise, `map` and
  //! `unknowns` numbered for the new input) and its report: totals and per-patch reports over every
  //! patch (the unchanged ones' from the previous fit), corrections, times and history of the
  //! changed patches' fit, c0_gap at 33 uniform parameters per curve.
  FitResult result;
  //! Per vertex of the new cut mesh, as vertex_closest_points on the whole network gives it.
  std::vector<VertexClosestPoint> closest;
  std::size_t refitted = 0;  //!< changed patches
  double fit_seconds = 0, deviation_seconds = 0;
};

//! The fit of `input` on `mesh` (the cut mesh of a quad layout on the base mesh of `previous.fitted`, fitted with
//! `options` as `previous` was) with only the changed patches refitted, at previous's n (in tolerance
//! mode too: the tolerance is then checked on the whole network).
//! Returns nullopt when a full fit is due instead: more than half of the patches changed, the
//! previous network's strips have different counts, or the tolerance is missed.
//! \throw SolverError, TopologyError from fit_patches.
std::optional<PartialRefit> refit_changed_patches(const LayoutFit& previous, const SurfaceMesh& mesh, const FitInput& input,
                                                  const FitOptions& options);

}  // namespace meshfit
