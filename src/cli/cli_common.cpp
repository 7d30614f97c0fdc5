#include "cli_common.h"

#include <sys/resource.h>

#include "meshfit/core/atomic_file.h"

namespace meshfit::cli {

void InputOptions::add_to(CLI::App& app) {
  app.add_option("INPUT", input, "mesh file (.obj .off .ply .stl) or shape:NAME for a built-in shape")->required();
  app.add_flag("--repair", repair, "split non-manifold vertices into one vertex per fan instead of refusing the mesh");
}

LoadOptions InputOptions::load_options() const {
  LoadOptions o;
  o.build.split_non_manifold_vertices = repair;
  return o;
}

nlohmann::json problems_json(const BuildResult& build) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : build.problems) {
    const char* action = p.action == ProblemAction::refused ? "refused" : p.action == ProblemAction::repaired ? "repaired" : "noted";
    a.push_back({{"kind", problem_name(p.kind)}, {"action", action}, {"count", p.count}, {"first", p.first_faces}, {"message", p.message}});
  }
  return a;
}

std::size_t peak_rss_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;  // Linux reports kilobytes
}

void write_json_file(const std::string& path, const nlohmann::json& j) { write_file_atomically(path, j.dump(2) + "\n"); }

}  // namespace meshfit::cli
