// meshfit_subdivide INPUT ITERATIONS OUTPUT: the mesh (any file meshfit reads, or shape:NAME)
// Loop-subdivided ITERATIONS times (4^ITERATIONS times the faces), written to OUTPUT (format
// from the extension). Makes the big meshes of the scaling series (scripts/scaling-report).

#include <charconv>
#include <iostream>
#include <string>

#include "loop_subdivide.h"
#include "meshfit/core/error.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/mesh/write_mesh.h"

int main(int argc, char** argv) {
  using namespace meshfit;
  if (argc != 4) {
    std::cerr << "usage: meshfit_subdivide INPUT ITERATIONS OUTPUT\n";
    return 2;
  }
  const std::string count = argv[2];
  int iterations = -1;
  const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), iterations);
  if (ec != std::errc() || end != count.data() + count.size() || iterations < 0 || iterations > 8) {
    std::cerr << "meshfit_subdivide: error: ITERATIONS must be an integer in 0..8, not '" << count << "'\n";
    return 2;
  }
  try {
    const LoadedMesh loaded = load_mesh_or_throw(argv[1]);
    const SurfaceMesh mesh = loop_subdivide(loaded.build.mesh, iterations);
    write_mesh(argv[3], to_soup(mesh, argv[3]));
    std::cout << argv[3] << ": " << mesh.n_faces() << " faces, " << mesh.n_vertices() << " vertices\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "meshfit_subdivide: error: " << e.what() << "\n";
    return exit_code(e);
  }
}
