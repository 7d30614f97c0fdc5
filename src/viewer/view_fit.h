#pragma once
//! \file
//! Fitting a `meshfit view` session's layout: fit_layout (the pipeline of `meshfit fit`, with its
//! reuse and partial refit of the previous fit after an edit) with the options the page can choose,
//! and the fit as the page's JSON and as STEP or IGES bytes. The fit is not an edit-script
//! operation: it changes nothing in the session.

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshfit/fit/fit_layout.h"
#include "viewer/view_session.h"

namespace meshfit::view {

//! What the page can choose (FitLayoutOptions otherwise at their defaults).
struct ViewFitOptions {
  int control_points = FitOptions{}.control_points;
  //! Largest vertex deviation relative to the bounding-box diagonal: the layout is subdivided up to
  //! max_subdivisions times, then the counts raised up to max_control_points (as `meshfit fit --tolerance`).
  std::optional<double> tolerance{};
  //! With a tolerance: which strips get more control points (FitOptions::refinement).
  Refinement refinement = FitOptions{}.refinement;
  int max_control_points = FitOptions{}.max_control_points;
  int max_subdivisions = FitLayoutOptions{}.max_subdivisions;
  Parametrization parametrization = FitOptions{}.parametrization;
  double smoothing = FitOptions{}.smoothing;
  //! Rounds of fairness that follows the data (FitOptions::fairness_rounds; 0: none).
  int fairness_rounds = FitOptions{}.fairness_rounds;
  //! Parameter corrections at most (paper §3.2, Step 2); 0: fit once at the initial parameters.
  int corrections = FitOptions{}.max_corrections;
  //! Over-relaxation of the parameter correction, in [1, 2] (FitOptions::relaxation; 1: plain).
  double relaxation = FitOptions{}.relaxation;
  //! Quadrangulation: join left-over triangles through the quads between them
  //! (QuadrangulateOptions::walk_triangles); off, each is split into three quads.
  bool walk = QuadrangulateOptions{}.walk_triangles;
  bool operator==(const ViewFitOptions&) const = default;
};

//! The pipeline's options for the page's: what `meshfit fit` runs with the same values.
FitLayoutOptions layout_fit_options(const ViewFitOptions& options);

//! Reads {"control_points": 4..200, "tolerance": null | > 0, "refine": "uniform" | "strips", "max_control_points": 4..200, "max_subdivisions": 0..6,
//! "parametrization": "harmonic" | "coons" | "auto", "smoothing": 0..1e6, "fairness_rounds": 0..100, "corrections": 0..1000,
//! "relaxation": 1..2, "walk": true | false};
//! every key optional, no others.
//! \throw MalformedOp for another key, a wrong type or a value out of range (naming the key).
ViewFitOptions fit_options_from_json(const nlohmann::json& j);

//! A fit of a session state.
struct ViewFit : LayoutFit {
  std::shared_ptr<const ViewState> state;  //!< the state that was fitted
  ViewFitOptions view_options;
};

//! What a fit reports while it runs and the flag that stops it (each optional): fit_layout's stage
//! names and the pipeline's progress fraction of the current stage, called from the fitting thread.
struct FitMonitor {
  std::function<void(std::string_view)> stage{};
  std::function<void(double)> progress{};
  //! Polled by the fit (FitOptions::cancel); once set the fit throws Cancelled.
  const std::atomic<bool>* cancel = nullptr;
};

//! Fits `state->layout` with fit_layout, reusing or partly refitting `previous` (fit_layout.h).
//! \throw EditRefused when the layout cannot be made all quads; InvalidInputError for bad options;
//!        SolverError, TopologyError from fit_patches; Cancelled when monitor.cancel was set.
std::shared_ptr<const ViewFit> fit_view(std::shared_ptr<const ViewState> state, const ViewFitOptions& options,
                                        const ViewFit* previous = nullptr, const FitMonitor& monitor = {});

//! The memory a fit may take at its largest, from a model of the fit's peak resident memory
//! (measured on the corpus, docs/view.md): the sparse factor of the least squares grows like
//! U log U for U = patches x n^2 unknowns, the points and the mesh like the faces. With a tolerance
//! the largest fit is the one after every allowed subdivision (patches x 4^max_subdivisions) at
//! max_control_points; otherwise the layout's quads at control_points.
struct FitMemoryEstimate {
  std::size_t patches = 0;  //!< quads of the largest fit
  int control_points = 0;   //!< per side, of the largest fit
  std::size_t bytes = 0;
};
//! `quads`: the patches of the layout made all quads (quad_patch_count).
FitMemoryEstimate estimate_fit_memory(std::size_t quads, std::size_t faces, const ViewFitOptions& options);
//! The largest control points per side whose fit of `quads` quads (times 4^subdivisions) stays
//! within `budget` bytes by estimate_fit_memory; 3 when not even 4 does.
int largest_control_points(std::size_t quads, std::size_t faces, int subdivisions, std::size_t budget);
//! The patches of `layout` made all quads (quadrangulate on a copy); the live patches when it
//! cannot be made all quads.
std::size_t quad_patch_count(const PatchLayout& layout, const ViewFitOptions& options);
//! Half of the machine's physical memory: the default budget of the editor's fits.
std::size_t default_memory_budget();
//! "2.1 GB", "340 MB".
std::string format_bytes(std::size_t bytes);

//! The options as fit_options_from_json reads them (every key).
nlohmann::json fit_options_json(const ViewFitOptions& options);

//! {"stale": bool, "control_points", "degree", "parametrization", "tolerance", "tolerance_met",
//!  "patches", "subdivisions", "refitted", "seconds", "step_seconds": {"quadrangulate", "subdivide", "cut", "fit", "deviation"}, "diagonal", "deviation": {"vertices", "max", "rms", "max_relative",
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
