// consumer MESH.off: writes a sphere made in code to MESH.off, reads it back and fits it with the
// installed library's pipeline (fit_mesh: segment, quadrangulate, cut, fit, deviation) with its
// default options, and prints one line the install test checks:
//   patches P, control points N, max deviation D of the diagonal

#include <cstdio>
#include <iostream>
#include <memory>

#include "meshfit/core/error.h"
#include "meshfit/fit/fit_layout.h"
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
    const MeshFit fit = fit_mesh(mesh, {});
    const FitReport& report = fit.fit.result.report;
    std::printf("patches %zu, control points %d, max deviation %.3g of the diagonal\n", fit.fit.input.n_patches(), report.control_points,
                report.diagonal > 0 ? fit.fit.deviation.max / report.diagonal : 0.0);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return exit_code(e);
  }
  return 0;
}
