// meshfit info INPUT [--json] [--repair]

#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/mesh_info.h"

namespace meshfit::cli {
namespace {

struct InfoArgs {
  InputOptions input;
  bool json = false;
};

nlohmann::json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

int run_info(const InfoArgs& args) {
  const LoadedMesh loaded = load_mesh(args.input.input, args.input.load_options());
  const BuildResult& build = loaded.build;
  nlohmann::json j;
  j["input"] = loaded.source;
  j["format"] = format_name(loaded.format);
  j["file"] = {{"vertices", loaded.soup_vertices}, {"faces", loaded.soup_faces}};
  j["usable"] = build.usable();
  j["problems"] = problems_json(build);
  j["seconds"] = {{"read", loaded.read_seconds}, {"build", loaded.build_seconds}};
  j["peak_rss_bytes"] = peak_rss_bytes();
  if (build.usable()) {
    const MeshInfo info = compute_mesh_info(build.mesh);
    j["vertices"] = info.vertices;
    j["faces"] = info.faces;
    j["edges"] = info.edges;
    j["boundary_loops"] = info.boundary_loops;
    nlohmann::json comps = nlohmann::json::array();
    for (const auto& c : info.components)
      comps.push_back({{"vertices", c.vertices}, {"edges", c.edges}, {"faces", c.faces}, {"boundary_loops", c.boundary_loops},
                       {"euler_characteristic", c.euler_characteristic}, {"genus", c.genus}});
    j["components"] = comps;
    j["bounding_box"] = {{"min", vec_json(info.bbox_min)}, {"max", vec_json(info.bbox_max)}, {"diagonal", info.diagonal}};
    j["mean_edge_length"] = info.mean_edge_length;
    // The working mesh `meshfit segment` and `meshfit fit` start from with their default options.
    const std::shared_ptr<const SurfaceMesh> mesh(std::shared_ptr<const SurfaceMesh>(), &build.mesh);
    const WorkingMesh working = working_mesh_for(mesh, SegmentationArgs{}.options());
    j["working_mesh"] = {{"vertices", working.mesh->n_vertices()}, {"faces", working.mesh->n_faces()}, {"split_edges", working.split_edges}};
  }

  if (args.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "input:           " << loaded.source << " (" << format_name(loaded.format) << ", " << loaded.soup_vertices
              << " vertices and " << loaded.soup_faces << " faces in the file)\n";
    if (build.usable()) {
      std::cout << "vertices:        " << j["vertices"] << "\n"
                << "faces:           " << j["faces"] << "\n"
                << "edges:           " << j["edges"] << "\n"
                << "boundary loops:  " << j["boundary_loops"] << "\n"
                << "components:      " << j["components"].size() << "\n"
                << "working mesh:    " << j["working_mesh"]["faces"] << " faces (" << j["working_mesh"]["split_edges"]
                << " long edges split for the default patch size)\n";
      std::size_t i = 0;
      for (const auto& c : j["components"])
        std::cout << "  component " << i++ << ": " << c["faces"] << " faces, " << c["vertices"] << " vertices, genus " << c["genus"]
                  << ", " << c["boundary_loops"] << " boundary loops, euler characteristic " << c["euler_characteristic"] << "\n";
      const auto& bb = j["bounding_box"];
      std::cout << "bounding box:    " << bb["min"].dump() << " .. " << bb["max"].dump() << "\n"
                << "diagonal:        " << bb["diagonal"] << "\n"
                << "mean edge:       " << j["mean_edge_length"] << "\n";
    }
    if (build.problems.empty()) {
      std::cout << "problems:        none\n";
    } else {
      std::cout << "problems:\n";
      for (const auto& p : j["problems"]) std::cout << "  [" << p["action"].get<std::string>() << "] " << p["message"].get<std::string>() << "\n";
    }
  }
  if (!build.usable()) {
    std::cerr << "meshfit: error: " << build.refusal() << "\n";
    return 3;
  }
  return 0;
}

}  // namespace

Command add_info_command(CLI::App& parent) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* app = parent.add_subcommand("info", "Print counts, topology, size and every problem found in a mesh");
  args->input.add_to(*app);
  app->add_flag("--json", args->json, "print one JSON object instead of text");
  return {app, [args] { return run_info(*args); }};
}

}  // namespace meshfit::cli
