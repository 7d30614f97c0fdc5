// Load a mesh (file or shape:NAME), print what the builder found and the genus of each component.
//   example_mesh_topology shape:genus2

#include <iostream>

#include "meshfit/core/error.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/mesh/mesh_info.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: example_mesh_topology INPUT\n";
    return 2;
  }
  try {
    const meshfit::LoadedMesh loaded = meshfit::load_mesh_or_throw(argv[1]);
    for (const auto& p : loaded.build.problems) std::cout << p.message << "\n";
    const meshfit::MeshInfo info = meshfit::compute_mesh_info(loaded.build.mesh);
    for (std::size_t i = 0; i < info.components.size(); ++i)
      std::cout << "component " << i << ": genus " << info.components[i].genus << ", " << info.components[i].boundary_loops
                << " boundary loops\n";
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return meshfit::exit_code(e);
  }
  return 0;
}
