#pragma once
// Shared pieces of the `meshfit` subcommands.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/load_mesh.h"

namespace meshfit::cli {

//! The quadrangulation's report as the `fit` and `segment` reports write it.
nlohmann::json quadrangulate_json(const QuadrangulateReport& r);

//! A subcommand: its CLI11 app and the function that runs it once parsed (returns the exit code).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

//! Options every command that reads a mesh has: INPUT and --repair.
struct InputOptions {
  std::string input;
  bool repair = false;
  void add_to(CLI::App& app);
  LoadOptions load_options() const;
};

//! The automatic segmentation's options (paper 2.1-2.3), shared by `segment` and `fit`: user
//! corners, seed, disk test, refinement bound, smoothing, patch size, crease corners.
struct SegmentationArgs {
  std::string corners;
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
  double working_edge = SegmentLayoutOptions{}.working_edge;
  static constexpr double default_patch_size = 0.1;
  static constexpr double default_min_patch_faces = 200;
  static constexpr double default_crease_angle = 45;
  //! Adds the options; without `--corners` when `with_corners` is false (a command that starts
  //! from a layout, which keeps its own user corners). Returns the `--corners` option, or null.
  CLI::Option* add_to(CLI::App& app, bool with_corners = true);
  //! The options, with the corner file read (IoError / InvalidInputError naming it).
  SegmentLayoutOptions options() const;
  //! The quadrangulation's options (the all-quad layout of the automatic segmentation).
  QuadrangulateOptions quadrangulate_options() const;
  //! What to try, in order, when the automatic layout from `options()` cannot be built or
  //! quadrangulated: without the crease corners, then without the size corners too (the paper's
  //! segmentation) — each only where the default was used, not an explicit value. May be empty.
  std::vector<SegmentLayoutOptions> fallbacks(const SegmentLayoutOptions& first) const;
};

//! -q/--quiet and --progress, for the commands that draw stage progress (progress.h).
struct ProgressArgs {
  bool quiet = false;  //!< no progress and no summary
  bool force = false;  //!< progress even when stderr is not a terminal
  void add_to(CLI::App& app);
};

//! The problems of a build as JSON (kind, action, count, first, message).
nlohmann::json problems_json(const BuildResult& build);

//! Peak resident memory of this process so far (getrusage's ru_maxrss), in bytes.
std::size_t peak_rss_bytes();

//! Writes JSON (pretty, trailing newline) to a file atomically.
void write_json_file(const std::string& path, const nlohmann::json& j);

Command add_info_command(CLI::App& parent);
Command add_segment_command(CLI::App& parent);
Command add_edit_command(CLI::App& parent);
Command add_fit_command(CLI::App& parent);
Command add_view_command(CLI::App& parent);
Command add_render_command(CLI::App& parent);

}  // namespace meshfit::cli
