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
#include "meshfit/pipeline/fit_job.h"

namespace meshfit::cli {

//! A subcommand: its CLI11 app and the function that runs it once parsed (returns the exit code).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

//! Adds the segmentation settings' options (SegmentationSettings) to `app`, bound to `settings`;
//! without `--corners` when `with_corners` is false. Returns the `--corners` option, or null.
CLI::Option* add_segmentation_options(CLI::App& app, SegmentationSettings& settings, bool with_corners);

//! Options every command that reads a mesh has: INPUT and --repair.
struct InputOptions {
  std::string input;
  bool repair = false;
  void add_to(CLI::App& app);
  LoadOptions load_options() const;
};

//! The segmentation settings (SegmentationSettings) with their command-line options, shared by
//! `segment`, `edit`, `fit` and `view`.
struct SegmentationArgs : SegmentationSettings {
  //! Adds the options; without `--corners` when `with_corners` is false (a command that starts
  //! from a layout, which keeps its own user corners). Returns the `--corners` option, or null.
  CLI::Option* add_to(CLI::App& app, bool with_corners = true) { return add_segmentation_options(app, *this, with_corners); }
};

//! -q/--quiet and --progress, for the commands that draw stage progress (progress.h).
struct ProgressArgs {
  bool quiet = false;  //!< no progress and no summary
  bool force = false;  //!< progress even when stderr is not a terminal
  void add_to(CLI::App& app);
};

Command add_info_command(CLI::App& parent);
Command add_segment_command(CLI::App& parent);
Command add_edit_command(CLI::App& parent);
Command add_fit_command(CLI::App& parent);
Command add_view_command(CLI::App& parent);
Command add_render_command(CLI::App& parent);

}  // namespace meshfit::cli
