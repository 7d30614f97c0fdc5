#pragma once
//! \file
//! The one fitting pipeline behind `meshfit fit` and the editor's fits (paper §3 on a layout of
//! §2.3–2.4): the layout made all quads (quadrangulate), subdivided when asked or when a tolerance
//! needs it, cut along its curves, fitted (fit_patches), and every vertex projected onto the fitted
//! surfaces for the deviation.
//!
//! Resolution: with FitOptions::tolerance, the layout is first subdivided (every quad into four) up
//! to `max_subdivisions` times with n fixed, while the largest distance at the input's vertices
//! (FitOptions::data_vertices: the cut's added vertices are not data) misses the tolerance and the
//! layout can be subdivided; then fit_patches raises the counts.
//!
//! After an edit (`previous`: the fit of an earlier layout on the same mesh with the same options),
//! triangles are paired as in the previous fit where the curve between a pair is still there, so an
//! edit does not re-pair triangles far from it. The previous fit is reused whole when the quad
//! layout is the same. Otherwise only the patches that changed are fitted again (partial_refit.h),
//! the curves they share with unchanged patches held at those patches' control points (C0 stays
//! exact) at the previous n and subdivision count — unless more than half of the patches changed or,
//! with a tolerance, the partial fit misses it; then every patch is fitted. A partial refit is not
//! the fit a full refit would give: the boundaries between changed and unchanged patches stay where
//! a full fit would move them a little.

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "meshfit/core/statistics.h"
#include "meshfit/fit/deviation.h"
#include "meshfit/fit/fit_input.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/patch_layout.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/segment_layout.h"

namespace meshfit {

struct FitLayoutOptions {
  //! The fit of the quad patches: n or a tolerance, degree, parametrization, corrections, ...
  //! `fit.progress` is also called during the deviation, with the fraction of vertices projected.
  FitOptions fit{};
  //! How triangle patches become quads. Its prefer_merge_across is replaced by the previous fit's
  //! pairs when fit_layout is given one.
  QuadrangulateOptions quadrangulate{};
  //! Subdivisions of the quad layout before the first fit, whatever the tolerance.
  int subdivide = 0;
  //! With a tolerance: further subdivisions at most, with n fixed, before n is raised.
  int max_subdivisions = 2;
  //! When set, called from the calling thread with the name of each stage as it starts:
  //! "quadrangulate", "subdivide", "cut", "fit", "deviation". It does not change the result.
  std::function<void(std::string_view)> stage{};
};

//! Whether two option sets give the same fit (everything but the callbacks).
bool same_fit(const FitLayoutOptions& a, const FitLayoutOptions& b);

//! Wall or CPU seconds of fit_layout's stages; a stage met several times adds up.
struct FitStageSeconds {
  double quadrangulate = 0, subdivide = 0, cut = 0, fit = 0, deviation = 0, total = 0;
};

struct LayoutFit {
  FitLayoutOptions options;  //!< as given, without the callbacks
  PatchLayout quads;         //!< the layout made all quads, before any subdivision
  std::string quads_text;    //!< layout_to_text(quads): what a later fit compares to reuse this one
  //! How quadrangulate made `quads` (pairs merged, triangles walked or split, quad quality).
  QuadrangulateReport quadrangulation;
  //! The curves that quadrangulate merged two triangles across, as curve_positions of the input
  //! layout: the next fit prefers the same pairs.
  std::vector<std::vector<Vec3>> merged_paths;
  PatchLayout fitted;       //!< `quads` subdivided `subdivisions` times: the layout whose patches were fitted
  int subdivisions = 0;
  std::string subdivision_stopped;  //!< why a tolerance's subdivision gave up (n was raised instead), if it did
  CutLayout cut;                    //!< fitted.cut(): its mesh has fitted.base()'s vertices first
  FitInput input;
  std::vector<PatchId> patch_origin;  //!< per fitted patch, its id in `fitted`
  FitResult result;
  //! Per vertex of cut.mesh, its closest point on the surfaces of its patches.
  std::vector<VertexClosestPoint> closest;
  //! The vertices of the input layout's mesh (the first ones of cut.mesh) and their deviation.
  std::size_t deviation_vertices = 0;
  MaxRms deviation;
  //! The other way: the fitted surfaces sampled against the input layout's mesh (surface_to_mesh).
  SurfaceToMesh surface_to_mesh;
  //! Patches fitted by the call that made this: 0 when reused whole, all of them for a full fit.
  std::size_t refitted = 0;
  FitStageSeconds wall, cpu;  //!< of the call that made this (all 0 but the total when reused)

  //! The distances of the input layout's mesh vertices to the surfaces.
  std::vector<double> vertex_distances() const;
};

//! Fits `layout` (see the file comment), reusing or partly refitting `previous` when it is a fit of
//! a layout on the same mesh with the same options.
//! \throw EditRefused when the layout cannot be made all quads (or subdivided, with `subdivide`);
//!        InvalidInputError for bad options; SolverError, TopologyError from fit_patches.
LayoutFit fit_layout(const PatchLayout& layout, const FitLayoutOptions& options, const LayoutFit* previous = nullptr);

//! A curve's path as the positions of its points, in whichever direction is lexicographically
//! smaller (x, then y, then z): equal for two curves exactly when their paths are the same points,
//! in either direction.
std::vector<Vec3> curve_positions(const PatchLayout& layout, CurveId curve);

//! The whole job of `meshfit fit` from a mesh: a layout (segmented, or given), an edit script
//! replayed on it (paper §2.4), then fit_layout.
struct FitMeshOptions {
  //! The segmentations to try in turn (segment_layout), when there is no `layout`: the next one when
  //! a layout cannot be built or made all quads with the one before. Only the first is tried with
  //! edits, whose ids belong to one layout.
  std::vector<SegmentLayoutOptions> segmentations{SegmentLayoutOptions{}};
  //! The layout to fit instead of segmenting (on the same mesh).
  std::optional<PatchLayout> layout{};
  //! Replayed in order on the layout before it is made all quads; all or nothing.
  std::optional<EditScript> edits{};
  FitLayoutOptions fit{};
  //! When set, called with "segment" and "edits" as those stages start (fit.stage for the rest).
  std::function<void(std::string_view)> stage{};
};

struct MeshFit {
  std::size_t segmentation = 0;        //!< the index in FitMeshOptions::segmentations that was used
  std::vector<std::string> fallbacks;  //!< why each earlier segmentation was given up
  std::size_t tiles = 0;               //!< of the segmentation (0 for a given layout)
  std::size_t refinements = 0;         //!< mesh refinement passes of the segmentation
  std::string boundary_fans_because;   //!< SegmentedLayout::boundary_fans_because
  //! The working mesh the layout, cut and fit points live on (segment_layout.h; the given layout's
  //! mesh): its size, and the edges split to make it before any refinement pass.
  std::size_t working_vertices = 0, working_faces = 0, working_split_edges = 0;
  std::string working_because;  //!< why the input itself had no room (SegmentedLayout::working_because)
  std::size_t corners = 0;             //!< of the layout after the edits, before quadrangulation
  //! Wall seconds of the segmentation's tiles and layout; CPU seconds of the whole segmentation
  //! (all attempts); wall and CPU seconds of the edits.
  double tiles_seconds = 0, layout_seconds = 0, segment_cpu_seconds = 0, edits_seconds = 0, edits_cpu_seconds = 0;
  LayoutFit fit;
};

//! \throw as segment_layout (the last segmentation's failure), apply_edit_script and fit_layout.
MeshFit fit_mesh(std::shared_ptr<const SurfaceMesh> mesh, const FitMeshOptions& options);

}  // namespace meshfit
