#pragma once
// Patch networks built by hand for the fit tests: grids split along grid lines, cubed spheres.

#include <functional>

#include "meshfit/fit/fit_input.h"
#include "meshfit/mesh/surface_mesh.h"

namespace meshfit::test {

struct TestNetwork {
  SurfaceMesh mesh;
  FitInput input;
};

// z = height(x, y) over [0,1]^2, nx by ny cells, split into px by py patches along grid lines
// (nx divisible by px, ny by py). Patch I + px * J covers [I/px, (I+1)/px] x [J/py, (J+1)/py].
TestNetwork grid_network(int nx, int ny, int px, int py, const std::function<double(double, double)>& height = {});

// The cube [-1,1]^3 with k by k cells per face, projected onto the unit sphere when `sphere`,
// one quad patch per cube face (6 patches, 12 curves, 8 corners; closed).
TestNetwork cube_network(int k, bool sphere, double scale = 1.0);

// The (sphere-projected) cube without its -z face as ONE quad patch whose four sides are the edges
// of the missing face: a strongly curved patch (5/6 of a sphere) bounded by a small loop.
TestNetwork open_box_patch(int k);

}  // namespace meshfit::test
