// consumer MESH.off: writes a sphere made in code to MESH.off, reads it back, segments, quadrangulates
// and fits it with the installed library with its default options, and prints one line the install
// test checks:
//   patches P, control points N, max deviation D of the diagonal

#include <cstdio>
#include <iostream>
#include <memory>

#include "meshfit/core/error.h"
#include "meshfit/fit/fit_input.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/mesh/write_mesh.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer MESH.off\n";
    return 2;
  }
  using namespace meshfit;
  try {
    write_mesh(argv[1], shapes::icosphere(3));
    const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(argv[1]).build.mesh);
    PatchLayout layout = segment_layout(mesh).rough.layout;
    quadrangulate(layout);
    const CutLayout cut = layout.cut();
    const FitResult fit = fit_patches(cut.mesh, fit_input_from_layout(layout, cut));
    std::printf("patches %zu, control points %d, max deviation %.3g of the diagonal\n", layout.n_alive_patches(),
                fit.report.control_points, fit.report.max_relative());
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return exit_code(e);
  }
  return 0;
}
