#pragma once
// Checks of the export against OpenCASCADE read-backs, for shapes made in code and for fitted
// corpus meshes (call check_cad_export from any test that has a fitted network).

#include <filesystem>

#include "fit_test_meshes.h"
#include "meshfit/fit/fit_patches.h"

namespace meshfit::test {

struct FittedNetwork {
  SurfaceMesh mesh;
  FitInput input;
  PatchNetwork network;
};

// Fits `net` with fit_patches (6 control points per side unless told otherwise).
FittedNetwork fit_test_network(TestNetwork net, const FitOptions& options = {.control_points = 6});

// `a` and `b` side by side as one mesh and one network (b's vertices, patches and curves renumbered
// after a's), b moved by `offset`.
TestNetwork disjoint_union(const TestNetwork& a, const TestNetwork& b, const Vec3& offset);

// `net` without the patches in `removed` (their faces dropped, vertices renumbered): e.g. the cubed
// sphere without two opposite faces, a tube with two boundary loops.
TestNetwork without_patches(const TestNetwork& net, const std::vector<std::size_t>& removed);

// Writes the network's B-rep as STEP and IGES under `dir`, reads both back with OpenCASCADE and
// checks (gtest EXPECTs) that:
// - STEP: valid (BRepCheck); one face per patch; each closed mesh component a closed shell and a
//   solid, each open one an open shell; free edges only on open components, one free-edge loop per
//   mesh boundary loop; per mesh vertex, its distance to the read-back faces of its patches equals
//   vertex_closest_points' within 1e-9 of the mesh's bounding-box diagonal, every vertex: the
//   read-back distance is OpenCASCADE's global projection (GeomAPI_ProjectPointOnSurf, the edges,
//   the vertices) and a local search from our closest point's (u, v), the nearer of the two;
// - IGES: valid, one face per patch.
void check_cad_export(const SurfaceMesh& mesh, const FitInput& input, const PatchNetwork& network,
                      const std::filesystem::path& dir);

}  // namespace meshfit::test
