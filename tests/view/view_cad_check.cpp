// Checks a STEP (or IGES) file downloaded from `meshfit view` with the read-back of the export
// tests: read with OpenCASCADE (read_cad), checked (BRepCheck), one face per fitted patch, a closed
// mesh a closed shell and a solid without free edges, and the distances of the mesh's vertices to
// the read-back faces at most the fit's reported deviation (tests/cli/fit_command_test.cpp does the
// same for `meshfit fit`). Called by view_browser_test.mjs.
//
// view_cad_check FILE.step MESH FIT.json   (FIT.json: GET /api/fit of the fit that was downloaded)
// Exit 0 when every check holds, 1 otherwise (each failure on stderr), 2 for bad arguments.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "meshfit/export/brep_shape.h"
#include "meshfit/export/read_cad.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/mesh/mesh_info.h"

int main(int argc, char** argv) {
  using namespace meshfit;
  if (argc != 4) {
    std::cerr << "usage: view_cad_check FILE.step MESH FIT.json\n";
    return 2;
  }
  int failures = 0;
  const auto check = [&](bool ok, const std::string& what) {
    std::cout << (ok ? "ok: " : "FAILED: ") << what << "\n";
    if (!ok) ++failures;
  };
  try {
    std::ifstream in(argv[3]);
    const nlohmann::json fit = nlohmann::json::parse(in);
    const std::size_t patches = fit.at("patches").get<std::size_t>();
    const BrepShape shape = read_cad(argv[1]);
    const ShapeSummary s = summarize_shape(shape);
    check(s.valid, "the shape read back is valid " + s.check_message);
    check(s.faces == patches, "one face per fitted patch (" + std::to_string(s.faces) + " faces, " + std::to_string(patches) + " patches)");

    const LoadedMesh mesh = load_mesh_or_throw(argv[2]);
    const MeshInfo info = compute_mesh_info(mesh.build.mesh);
    if (info.boundary_loops == 0) {
      check(s.closed_shells == s.shells && s.shells == info.components.size(), "each closed mesh component is a closed shell");
      check(s.solids == info.components.size() && s.volume > 0, "and a solid of positive volume");
      check(s.free_edges == 0, "no free edges (" + std::to_string(s.free_edges) + ")");
    } else {
      check(s.free_edge_loops == info.boundary_loops, "one free-edge loop per mesh boundary loop");
    }

    std::vector<Vec3> points(mesh.build.mesh.positions().begin(), mesh.build.mesh.positions().end());
    const std::vector<double> d = distances_to_faces(shape, points);
    double max = 0, sum = 0;
    for (double x : d) max = std::max(max, x), sum += x * x;
    const double rms = std::sqrt(sum / static_cast<double>(d.size()));
    const double diagonal = fit.at("diagonal").get<double>();
    const double fit_max = fit.at("deviation").at("max").get<double>(), fit_rms = fit.at("deviation").at("rms").get<double>();
    std::ostringstream m;
    m << "vertex distances to the read-back faces: max " << max << " <= the fit's " << fit_max << ", rms " << rms << " <= " << fit_rms;
    check(max <= fit_max + 1e-9 * diagonal && rms <= fit_rms + 1e-9 * diagonal, m.str());
    // The fit measured the same vertices (unless the segmentation refined the mesh): the faces are
    // those surfaces, not something nearer by accident.
    if (fit.at("deviation").at("vertices").get<std::size_t>() == points.size())
      check(max > 0.9 * fit_max && rms > 0.9 * fit_rms, "and close to them (the faces are the fitted surfaces)");
  } catch (const std::exception& e) {
    std::cerr << "view_cad_check: " << e.what() << "\n";
    return 1;
  }
  return failures == 0 ? 0 : 1;
}
