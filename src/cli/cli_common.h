#pragma once
// Shared pieces of the `meshfit` subcommands.

#include <functional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "meshfit/mesh/load_mesh.h"

namespace meshfit::cli {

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

//! The problems of a build as JSON (kind, action, count, first, message).
nlohmann::json problems_json(const BuildResult& build);

//! Writes JSON (pretty, trailing newline) to a file atomically.
void write_json_file(const std::string& path, const nlohmann::json& j);

Command add_info_command(CLI::App& parent);
Command add_segment_command(CLI::App& parent);
Command add_view_command(CLI::App& parent);

}  // namespace meshfit::cli
