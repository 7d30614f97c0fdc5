// meshfit edit LAYOUT.json --mesh INPUT --ops EDITS.json -o NEW.json [--mesh-out OUT.ply] [--report FILE]

#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include "cli_common.h"
#include "meshfit/core/stopwatch.h"
#include "meshfit/core/error.h"
#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/mesh_hash.h"
#include "meshfit/mesh/write_mesh.h"

namespace meshfit::cli {
namespace {

struct EditArgs {
  std::string layout;
  std::string mesh;
  bool repair = false;
  std::string ops;
  std::string output;
  std::string mesh_out;
  std::string report;
  //! For add_corner / remove_corner when they segment the whole mesh again: the options and
  //! defaults of segment and fit (so a script gives the same layout here as with `meshfit fit
  //! --layout L --edits E`).
  SegmentationArgs segmentation;
};

nlohmann::json layout_summary(const PatchLayout& l) {
  std::size_t triangles = 0, quads = 0;
  for (const Patch& p : l.patches())
    if (p.alive) (p.is_triangle() ? triangles : quads) += 1;
  return {{"patches", {{"triangles", triangles}, {"quads", quads}}},
          {"curves", l.n_alive_curves()},
          {"corners", l.n_alive_corners()},
          {"user_corners", l.user_corners.size()}};
}

int run_edit(const EditArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  LoadOptions load;
  load.build.set_repair(args.repair);
  const LoadedMesh loaded = load_mesh_or_throw(args.mesh, load);
  // Not owning: `loaded` outlives every layout here.
  const std::shared_ptr<const SurfaceMesh> mesh(std::shared_ptr<const SurfaceMesh>(), &loaded.build.mesh);
  // On the mesh or its working mesh; InvalidInputError (exit 3) for another mesh or an invalid layout.
  PatchLayout layout = load_layout_for(args.layout, mesh, args.segmentation.options());
  const EditScript script = read_edit_script(args.ops);
  const nlohmann::json before = layout_summary(layout);

  EditScriptOptions options;
  options.segment = args.segmentation.options();
  nlohmann::json report;
  report["layout"] = args.layout;
  report["mesh"] = loaded.source;
  report["ops"] = args.ops;
  report["edits"] = script.edits.size();
  report["before"] = before;
  EditScriptReport applied;
  try {
    applied = apply_edit_script(layout, script, options);
  } catch (const EditScriptError& e) {
    // Nothing is written but the report, which says which edit failed and why.
    report["valid"] = false;
    report["applied"] = 0;
    report["failed"] = {{"index", e.index()}, {"op", e.operation()}, {"message", e.what()}};
    if (!args.report.empty()) write_json_file(args.report, report);
    std::cerr << "meshfit: error: " << e.what() << "\n";
    std::cerr << "meshfit: no edit applied, nothing written\n";
    return 3;
  }
  const SurfaceMesh& result_mesh = layout.base();
  if (!args.mesh_out.empty()) write_mesh(args.mesh_out, to_soup(result_mesh, loaded.source));
  save_layout(args.output, layout);

  report["valid"] = true;
  report["applied"] = applied.applied;
  report["failed"] = nullptr;
  report["after"] = layout_summary(layout);
  report["mesh_changed"] = applied.mesh_changed;
  nlohmann::json whole = nlohmann::json::array();
  for (const WholeSegmentation& w : applied.whole_segmentations) whole.push_back({{"index", w.index}, {"why", w.why}});
  report["whole_segmentations"] = std::move(whole);
  report["layout_mesh"] = {{"hash", mesh_hash(result_mesh)},
                           {"vertices", result_mesh.n_vertices()},
                           {"faces", result_mesh.n_faces()},
                           {"file", applied.mesh_changed ? (args.mesh_out.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.mesh_out))
                                                         : nlohmann::json(loaded.source)}};
  report["seconds"] = seconds_since(t0);
  if (!args.report.empty()) write_json_file(args.report, report);

  const nlohmann::json& after = report["after"];
  std::cout << "edits: " << applied.applied << " applied\n"
            << "patches: " << after["patches"]["triangles"].get<std::size_t>() + after["patches"]["quads"].get<std::size_t>() << " ("
            << after["patches"]["triangles"] << " triangles, " << after["patches"]["quads"] << " quads), curves: " << after["curves"]
            << "\nwritten: " << args.output << "\n";
  if (!args.mesh_out.empty()) std::cout << "written: " << args.mesh_out << "\n";
  for (const WholeSegmentation& w : applied.whole_segmentations)
    std::cerr << "meshfit: warning: edit " << w.index << " segmented the whole mesh again, replacing the edits before it: " << w.why << "\n";
  if (applied.mesh_changed && args.mesh_out.empty())
    std::cerr << "meshfit: warning: an edit refined the mesh, so the layout belongs to the refined mesh, which was not"
                 " written: add --mesh-out OUT.ply to be able to load the layout again\n";
  return 0;
}

}  // namespace

Command add_edit_command(CLI::App& parent) {
  auto args = std::make_shared<EditArgs>();
  CLI::App* app = parent.add_subcommand("edit", "Apply an edit script (meshfit-edits/1) to a patch layout (paper 2.4)");
  app->footer(
      "The edits are applied in order, all or nothing: at the first edit that cannot be applied (an unknown id, a curve\n"
      "that cannot be routed, a result that is not a valid layout) the command stops with the edit's index (from 0) and the\n"
      "reason, exit code 3, and writes nothing but --report. The script format is described in docs/edit-scripts.md.\n"
      "add_corner and remove_corner segment the mesh again (with the segmentation options of 'meshfit segment'); where\n"
      "that refines the mesh, the new layout belongs to the refined mesh: write it with --mesh-out to load the layout again.");
  app->add_option("LAYOUT", args->layout, "the layout (meshfit-layout/1 JSON) to edit")->required();
  app->add_option("--mesh", args->mesh, "the mesh the layout belongs to (the layout records its hash)")->required();
  app->add_flag("--repair", args->repair, "cut non-manifold edges and split non-manifold vertices (as when the layout was made)");
  app->add_option("--ops", args->ops, "the edit script (meshfit-edits/1 JSON)")->required();
  app->add_option("-o,--output", args->output, "output JSON: the edited layout")->required();
  app->add_option("--mesh-out", args->mesh_out, "output mesh: the mesh the edited layout belongs to (refined if an edit refined it)");
  args->segmentation.add_to(*app, false);
  app->add_option("--report", args->report, "write a JSON report (also when an edit fails: which one and why)");
  return {app, [args] { return run_edit(*args); }};
}

}  // namespace meshfit::cli
