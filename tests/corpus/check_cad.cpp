// check-cad MESH CAD_FILE: the independent check of a written STEP or IGES file against the mesh it
// was fitted to (support/cad_checker.h: OpenCASCADE's reader, its projections and a point–triangle
// distance tree of its own), printed as one JSON object; distances are fractions of the mesh's
// bounding-box diagonal, angles degrees. For scripts/corpus-report's columns.

#include <exception>
#include <iostream>

#include <nlohmann/json.hpp>

#include "support/cad_checker.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: check-cad MESH CAD_FILE\n";
    return 2;
  }
  try {
    const meshfit::test::CheckMesh mesh = meshfit::test::check_mesh_from_file(argv[1]);
    const meshfit::test::CadCheck c = meshfit::test::check_cad_file(argv[2], mesh);
    const nlohmann::json j = {{"read", c.read},
                              {"valid", c.valid},
                              {"faces", c.faces},
                              {"shells", c.shells},
                              {"closed_shells", c.closed_shells},
                              {"solids", c.solids},
                              {"free_edges", c.free_edges},
                              {"mesh_to_surface_max", c.mesh_to_surface_max},
                              {"mesh_to_surface_rms", c.mesh_to_surface_rms},
                              {"surface_to_mesh_max", c.surface_to_mesh_max},
                              {"surface_to_mesh_rms", c.surface_to_mesh_rms},
                              {"seam_samples", c.seam_samples},
                              {"seam_gap_max", c.seam_gap_max},
                              {"seam_angle_median", c.seam_angle_median},
                              {"seam_angle_p95", c.seam_angle_p95},
                              {"seam_angle_max", c.seam_angle_max}};
    std::cout << j.dump(1) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "check-cad: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
