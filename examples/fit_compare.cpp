// Fit a quad layout with each initial parametrization (coons, harmonic, auto) and print one line
// per method: the numbers to choose the default from.
//   example_fit_compare MESH LAYOUT.json [N]
// MESH is the layout's mesh (a file or shape:NAME, as `meshfit segment` was given; with refinement,
// the mesh `--tiles` wrote), N the control points per side (default 8). Every live patch must be a quad.

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "meshfit/core/error.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/load_mesh.h"

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::cerr << "usage: example_fit_compare MESH LAYOUT.json [N]\n";
    return 2;
  }
  using namespace meshfit;
  try {
    const int n = argc == 4 ? std::stoi(argv[3]) : 8;
    auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(argv[1]).build.mesh);
    const PatchLayout layout = load_layout(argv[2], mesh);
    const CutLayout cut = layout.cut();
    const FitInput input = fit_input_from_layout(layout, cut);
    std::printf("%zu patches, %zu cut-mesh vertices, n = %d\n", input.n_patches(), cut.mesh.n_vertices(), n);
    std::printf("%-9s %9s %9s %8s %11s %11s %8s %9s %9s %7s\n", "method", "param_s", "total_s", "iters", "max_rel", "rms_rel",
                "folded", "coons_fld", "fallback", "c0_gap");
    for (const Parametrization m : {Parametrization::coons, Parametrization::harmonic, Parametrization::automatic}) {
      const FitReport r = fit_patches(cut.mesh, input, {.control_points = n, .parametrization = m}).report;
      std::size_t coons_folded = 0;
      for (const PatchFitReport& p : r.patches) coons_folded += p.coons_flipped_faces;
      std::printf("%-9s %9.3f %9.3f %8d %11.3e %11.3e %8zu %9zu %9zu %7.1e\n", parametrization_name(m), r.seconds.parametrization,
                  r.seconds.total, r.corrections, r.max_relative(), r.rms_relative(), r.flipped_faces, coons_folded,
                  r.harmonic_fallbacks, r.c0_gap);
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return exit_code(e);
  }
  return 0;
}
