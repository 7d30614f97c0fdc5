#pragma once
//! \file
//! Fitting a `meshfit view` session's layout (paper §3) as `meshfit fit` does: a copy of the layout
//! made all quads (quadrangulate), cut, fitted with fit_patches, and each vertex of the cut mesh
//! projected onto the fitted surfaces (vertex_closest_points) for the deviation picture.
//!
//! What is refitted: a fit is reused whole when the quad layout and the options are those of the
//! previous fit (e.g. after an undo back to the fitted state or a re-fit without changes). Else,
//! when there is a previous fit with the same options on the same mesh, only the patches that
//! changed are refitted (view_refit.h): the curves they share with unchanged patches are held at
//! those patches' control points (fit_patches with FixedCurves), at the previous fit's control point
//! count n (in tolerance mode too, since fixed curves cannot follow a change of n), and only the
//! vertices of changed patches and on their boundaries are projected again. The fit is global, so
//! this is not the fit a full refit would give: the changed patches' boundaries with the rest stay,
//! where a full fit would move them a little. Every patch is refitted when there is no previous fit,
//! the options differ, more than half of the patches changed, or in tolerance mode the partial fit
//! misses the tolerance. The copy's triangles are paired as in the previous fit where the curve
//! between a pair is still there (ViewFit::merged_paths), so that an edit does not re-pair
//! triangles far from it and so change patches there.
//!
//! The fit is not an edit-script operation: it changes nothing in the session.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshfit/export/deviation.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/layout/quadrangulate.h"
#include "viewer/view_session.h"

namespace meshfit::view {

//! What the page can choose (FitOptions otherwise at their defaults).
struct ViewFitOptions {
  int control_points = FitOptions{}.control_points;
  //! Largest vertex deviation relative to the bounding-box diagonal; raises n up to max_control_points.
  std::optional<double> tolerance{};
  int max_control_points = FitOptions{}.max_control_points;
  Parametrization parametrization = FitOptions{}.parametrization;
  double smoothing = FitOptions{}.smoothing;
  //! Parameter corrections at most (paper §3.2, Step 2); 0: fit once at the initial parameters.
  int corrections = FitOptions{}.max_corrections;
  //! Over-relaxation of the parameter correction, in [1, 2] (FitOptions::relaxation; 1: plain).
  double relaxation = FitOptions{}.relaxation;
  //! Quadrangulation: join left-over triangles through the quads between them
  //! (QuadrangulateOptions::walk_triangles); off, each is split into three quads.
  bool walk = QuadrangulateOptions{}.walk_triangles;
  bool operator==(const ViewFitOptions&) const = default;
};

//! Reads {"control_points": 4..200, "tolerance": null | > 0, "max_control_points": 4..200,
//! "parametrization": "harmonic" | "coons" | "auto", "smoothing": >= 0, "corrections": 0..1000,
//! "relaxation": 1..2, "walk": true | false};
//! every key optional, no others.
//! \throw MalformedOp for another key, a wrong type or a value out of range (naming the key).
ViewFitOptions fit_options_from_json(const nlohmann::json& j);

struct ViewFit {
  std::shared_ptr<const ViewState> state;  //!< the state that was fitted
  ViewFitOptions options;
  PatchLayout quads;  //!< state->layout made all quads
  //! The curves of state->layout that quadrangulate merged two triangles across, as
  //! curve_positions: the next fit prefers the same pairs (QuadrangulateOptions::prefer_merge_across),
  //! so an edit does not re-pair triangles far from it and the partial refit stays partial.
  std::vector<std::vector<Vec3>> merged_paths;
  std::string quads_text;  //!< layout_to_text(quads): what a later fit compares to reuse this one
  //! How quadrangulate made `quads` (its JSON gives the pairs merged, the triangles walked together
  //! or to the boundary and the triangles split).
  QuadrangulateReport quadrangulation;
  CutLayout cut;
  FitInput input;
  std::vector<PatchId> patch_origin;  //!< per fitted patch, its id in `quads`
  FitResult result;
  //! Per vertex of cut.mesh, its closest point on the fitted surfaces.
  std::vector<VertexClosestPoint> closest;
  //! Max and RMS deviation over the vertices of the state's mesh (cut.mesh has them first).
  double max_deviation = 0, rms_deviation = 0, diagonal = 0;
  std::size_t refitted = 0;  //!< patches fitted by the call that made this (0: reused whole; all: a full fit)
  double seconds = 0;        //!< wall time of that call
  //! Its steps' wall times (0 for a reused fit): quadrangulate (with the comparison text), cut
  //! (and the fit input), fit (fit_patches; for a partial refit also finding the changed patches
  //! and assembling the network), deviation (vertex_closest_points, or the changed patches' vertices).
  struct StepSeconds {
    double quadrangulate = 0, cut = 0, fit = 0, deviation = 0;
  } step_seconds;
};

//! A curve's path as the positions of its points, in whichever direction is lexicographically
//! smaller (x, then y, then z): equal for two curves exactly when their paths are the same points,
//! in either direction.
std::vector<Vec3> curve_positions(const PatchLayout& layout, CurveId curve);

//! Fits `state` (see the file comment); reuses `previous` when its quad layout and options match.
//! \throw EditRefused when the layout cannot be made all quads; InvalidInputError for bad options;
//!        SolverError, TopologyError from fit_patches.
std::shared_ptr<const ViewFit> fit_view(std::shared_ptr<const ViewState> state, const ViewFitOptions& options,
                                        const ViewFit* previous = nullptr);

//! {"stale": bool, "control_points", "degree", "parametrization", "tolerance", "tolerance_met",
//!  "patches", "refitted", "seconds", "step_seconds": {"quadrangulate", "cut", "fit", "deviation"}, "diagonal", "deviation": {"vertices", "max", "rms", "max_relative",
//!  "rms_relative"}, "c0_gap", "options": {...}, "per_patch": [{"id", "origin", "points", "max", "rms",
//!  "flipped_faces"}]}; `stale` when the session's state is no longer the fitted one.
nlohmann::json fit_summary_json(const ViewFit& fit, bool stale);

//! The fitted surfaces sampled at the mesh: {"vertices", "faces", "positions": b64 float32 (each cut
//! mesh vertex's closest point on the surfaces), "triangles": b64 uint32 (the cut mesh's),
//! "deviation": b64 float32 (per vertex, its distance), "face_patch": b64 int32 (fitted patch per face),
//! "scale": the largest deviation (or the tolerance when one was asked for)}.
nlohmann::json fit_surface_json(const ViewFit& fit);

//! The fit as a STEP or IGES file (`extension` "step" or "iges"), written by export_network into a
//! fresh private temporary folder that is removed again, and returned as bytes.
//! \throw TopologyError when the B-rep fails its check; IoError when the file cannot be written.
std::string fit_cad_bytes(const ViewFit& fit, const std::string& extension, const std::string& product_name);

}  // namespace meshfit::view
