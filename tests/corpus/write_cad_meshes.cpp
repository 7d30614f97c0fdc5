// write-cad-meshes FOLDER: writes every generated CAD mesh (support/cad_meshes.h) into FOLDER as
// <name>.stl and prints one line per mesh: its path, triangles and what the solid is. For
// scripts/corpus-report and the benchmarks, which fit the meshes as files.

#include <exception>
#include <filesystem>
#include <iostream>

#include "support/cad_meshes.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: write-cad-meshes FOLDER\n";
    return 2;
  }
  try {
    const std::filesystem::path folder = argv[1];
    std::filesystem::create_directories(folder);
    for (const auto& spec : meshfit::test::cad_mesh_specs()) {
      const auto mesh = meshfit::test::make_cad_mesh(spec);
      const auto path = folder / (spec.name + ".stl");
      meshfit::test::write_binary_stl(mesh, "meshfit cad mesh " + spec.name, path);
      std::cout << path.string() << "\t" << mesh.triangles.size() << "\t" << spec.description << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "write-cad-meshes: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
