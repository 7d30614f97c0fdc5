#pragma once
//! \file
//! The whole job of `meshfit fit` as plain settings, shared by every front end (the command-line
//! tool, the Python module): the settings with their defaults and bounds, how they become
//! FitMeshOptions and ExportOptions, the run from a loaded mesh to the written files, and its JSON
//! report (the one `meshfit fit --report` writes).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshfit/core/error.h"
#include "meshfit/export/export_network.h"
#include "meshfit/fit/fit_layout.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/mesh/mesh_info.h"
#include "meshfit/segmentation/corners.h"
#include "meshfit/spline/knot_vector.h"

namespace meshfit {

//! A setting out of its range or of the wrong kind. Front ends that check their own options before
//! the work (the command-line parser) never see it; the others (the Python module: ValueError) do.
class OptionError : public InvalidInputError {
 public:
  using InvalidInputError::InvalidInputError;
};

//! A closed range of an integer setting.
struct IntRange {
  int min, max;
};

//! The automatic segmentation's settings (paper 2.1-2.3), shared by `segment`, `edit`, `fit` and
//! `view`: user corners, seed, disk test, refinement bound, smoothing, patch size, crease corners.
struct SegmentationSettings {
  //! A corner file (lines of 'x y z' or JSON); read by options().
  std::string corners;
  //! Corner points given directly instead of a file (set: as if a corner file was given).
  std::optional<std::vector<CornerPoint>> corner_points;
  std::optional<double> corner_tolerance;
  std::uint64_t seed = TileOptions{}.seed;
  DiskTest disk_test = DiskTest::exact;
  int max_refinements = SegmentTilesOptions{}.max_refinements;
  bool no_smooth = false;
  //! Quadrangulation: split every left-over triangle (QuadrangulateOptions::walk_triangles off).
  bool no_walk = false;
  //! TileOptions::max_tile_radius and crease_angle. Unset: the defaults below (chosen on the dev
  //! corpus, see the README) when there are no user corners, 0 (off) with them, so that a layout
  //! the user laid out with corners stays theirs.
  std::optional<double> patch_size;
  std::optional<double> crease_angle;
  //! TileOptions::min_tile_faces.
  double min_patch_faces = default_min_patch_faces;
  //! SegmentLayoutOptions::working_edge.
  double working_edge = SegmentLayoutOptions{}.working_edge;
  static constexpr double default_patch_size = 0.1;
  static constexpr double default_min_patch_faces = 200;
  static constexpr double default_crease_angle = 45;

  //! The crease angle of the fit's continuity and the quadrangulation: crease_angle when it is on,
  //! else the default one (creases stay C0 even when no corners are put on them).
  double fit_crease_angle() const { return crease_angle && *crease_angle > 0 ? *crease_angle : default_crease_angle; }
  //! Whether user corners were given (a file or points).
  bool has_corners() const { return !corners.empty() || corner_points.has_value(); }
  //! Checks the bounds the command-line parser checks: a positive corner tolerance, a
  //! non-negative refinement bound.
  //! \throw OptionError naming the option.
  void check() const;
  //! The options, with the corner file read.
  //! \throw OptionError for an out-of-range patch size, patch faces or crease angle (naming the
  //!        option); IoError / InvalidInputError naming the corner file.
  SegmentLayoutOptions options() const;
  //! The quadrangulation's options (the all-quad layout of the automatic segmentation).
  QuadrangulateOptions quadrangulate_options() const;
  //! What to try, in order, when the automatic layout from `options()` cannot be built or
  //! quadrangulated: without the crease corners, then without the size corners too (the paper's
  //! segmentation) — each only where the default was used, not an explicit value. May be empty.
  std::vector<SegmentLayoutOptions> fallbacks(const SegmentLayoutOptions& first) const;
};

//! Every setting of `meshfit fit` but its input (the mesh, read with LoadOptions) and its display
//! (progress, summary). Defaults are the library's (FitOptions, ExportOptions).
struct FitSettings {
  SegmentationSettings segmentation;
  std::string layout;  //!< a layout file to fit instead of segmenting
  std::string edits;   //!< an edit script file applied to the layout before fitting
  //! Unset: the default n, or degree + 1 when higher (the fewest a degree allows).
  std::optional<int> control_points;
  std::optional<double> tolerance;
  bool absolute = false;
  Refinement refinement = FitOptions{}.refinement;
  Parametrization parametrization = FitOptions{}.parametrization;
  double smoothing = FitOptions{}.smoothing;
  int fairness_rounds = FitOptions{}.fairness_rounds;
  int max_control_points = FitOptions{}.max_control_points;
  int degree = FitOptions{}.degree;
  int corrections = FitOptions{}.max_corrections;
  double min_improvement = FitOptions{}.min_improvement;
  double relaxation = FitOptions{}.relaxation;
  Continuity continuity = FitOptions{}.continuity;
  double g1_weight = FitOptions{}.g1_weight;
  int threads = 0;  //!< worker threads; 0: all cores
  std::vector<std::string> outputs;
  std::string deviation;  //!< a deviation PLY to write
  std::optional<double> deviation_scale;
  std::string units = "mm";
  std::string product;  //!< empty: the input's file name without its extension
  int obj_resolution = ExportOptions{}.obj_resolution;
  int subdivide = 0;
  int max_subdivisions = FitLayoutOptions{}.max_subdivisions;
  std::string report;  //!< a report file to write

  static constexpr IntRange control_points_range{4, 200};
  static constexpr IntRange subdivide_range{0, 6};
  static constexpr IntRange degree_range{1, max_spline_degree};
  static constexpr IntRange corrections_range{0, 1000};
  static constexpr IntRange fairness_rounds_range{0, FitOptions::max_fairness_rounds};
  static constexpr IntRange obj_resolution_range{1, 1000};
  static constexpr double min_relaxation = 1, max_relaxation = 2;
};

//! Checks every bound of the settings the command-line parser checks for `meshfit fit` (and
//! SegmentationSettings::check): integer
//! ranges, positive tolerance and deviation scale, non-negative smoothing and threads, min
//! improvement in [0, 1], relaxation in [1, 2], `absolute` only with a tolerance, a known
//! parametrization. Messages name the option as the tool spells it ("--control-points 3: ...").
//! \throw OptionError for the first setting out of bounds.
void check_fit_settings(const FitSettings& settings);

//! A job ready to run: what the settings say, checked before any mesh is read.
struct FitJob {
  std::vector<std::filesystem::path> outputs;
  ExportOptions export_options;  //!< its product name is set by run_fit_job when the settings have none
  //! The segmentations to try, the fit options and the edit script; `layout` is set by
  //! run_fit_job from FitSettings::layout, or by the caller.
  FitMeshOptions options;
};

//! Step 0 of the job: checks every output's extension and the unit, reads the edit script, and turns
//! the fit settings into options (not the segmentation's, which read the corner file: run_fit_job).
//! \throw InvalidInputError for an unknown extension or unit; IoError / InvalidInputError for the
//!        edit script.
FitJob prepare_fit_job(const FitSettings& settings);

//! Callbacks of a run, for progress displays; none changes the result.
struct FitJobCallbacks {
  //! Called with each stage's name as it starts: "segment", "layout", "edits", "quadrangulate",
  //! "subdivide", "cut", "fit", "deviation", "export".
  std::function<void(std::string_view)> stage{};
  //! When set, called with the fraction of the running stage done (see the stages' options).
  std::function<void(double)> fraction{};
};

struct FitJobResult {
  MeshInfo info;                       //!< of the input mesh
  MeshFit fit;                         //!< on the input mesh
  SegmentLayoutOptions segmentation;   //!< the segmentation used (FitMeshOptions::segmentations[fit.segmentation]), when segmented
  std::optional<ShapeSummary> shape;   //!< of the B-rep written, when there were outputs
  ExportOptions export_options;        //!< as the outputs were written (product name set)
  nlohmann::json report;               //!< what `meshfit fit --report` writes
};

//! The rest of the job on a loaded mesh (what `meshfit fit` does once it has read it): the layout
//! (segmented with the settings' segmentation and its fallbacks, loaded from FitSettings::layout, or
//! `job.options.layout`), the edits, the fit, the outputs (each whole or not at all), the deviation
//! PLY and the report file when asked. The work
//! runs in an arena of FitSettings::threads threads when that is set. The report's "seconds" and
//! "cpu_seconds" start with the mesh's read and build times.
//! \throw as SegmentationSettings::options, load_layout, fit_mesh, export_network, write_deviation_ply.
FitJobResult run_fit_job(FitJob job, std::shared_ptr<const LoadedMesh> mesh, const FitSettings& settings,
                         const FitJobCallbacks& callbacks = {});

//! The quadrangulation's report as the `fit` and `segment` reports write it.
nlohmann::json quadrangulate_json(const QuadrangulateReport& r);

//! The problems of a build as JSON (kind, action, count, first, message).
nlohmann::json problems_json(const BuildResult& build);

//! A B-rep's summary as the `fit` report writes it.
nlohmann::json shape_json(const ShapeSummary& s);

//! Writes JSON (pretty, trailing newline) to a file, whole or not at all.
//! \throw IoError when it cannot be written.
void write_json_file(const std::string& path, const nlohmann::json& j);

//! Peak resident memory of this process so far (getrusage's ru_maxrss), in bytes.
std::size_t peak_rss_bytes();

}  // namespace meshfit
