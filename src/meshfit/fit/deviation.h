#pragma once
//! \file
//! Deviation of a mesh from its fitted patch network, both ways: per vertex, the closest point on
//! the surfaces of the patches it belongs to, and its distance (mesh -> surface); and samples of
//! the surfaces to the closest point of the mesh (surface -> mesh), which sees where a surface
//! bulges away from the mesh between its fitting points.

#include <functional>
#include <vector>

#include "meshfit/fit/fit_input.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

//! Per mesh vertex, the patches of its faces (ascending, no repeats): one for an inner vertex of a
//! patch, two or more on curves and at corners.
//! \pre input.face_patch.size() == mesh.n_faces()
std::vector<std::vector<std::size_t>> vertex_patches(const SurfaceMesh& mesh, const FitInput& input);

//! The projection vertex_deviation uses by default: SurfaceProjector's branch and bound (the global
//! closest point on each patch, folded ones included) with Newton's default tolerances.
inline ClosestPointOptions deviation_projection() { return {}; }

//! A mesh vertex's nearest point on the fitted surfaces: the patch (of vertex_patches) and its
//! closest point there.
struct VertexClosestPoint {
  std::size_t patch = 0;
  SurfaceClosestPoint closest;
};

//! Per mesh vertex, its closest point on the surfaces of the patches it belongs to (the nearest
//! over vertex_patches; the first of equally near ones). An isolated vertex (no patch) gets patch 0
//! and itself as the point, distance 0. Parallel over vertices (TBB); the result does not depend on
//! the thread count. `progress`, when set, is called with the fraction of the vertices done (about
//! every 1 %, from any of the working threads, so it must be thread-safe); it does not change the
//! result.
//! \throw as vertex_deviation.
std::vector<VertexClosestPoint> vertex_closest_points(const SurfaceMesh& mesh, const FitInput& input, const PatchNetwork& network,
                                                      const ClosestPointOptions& options = deviation_projection(),
                                                      const std::function<void(double)>& progress = {});

//! vertex_closest_points for the listed vertices only (result[i] is vertices[i]'s), given their
//! patches (`patches_of`, as vertex_patches makes them): only the patches those vertices touch get a
//! projector. The same closest points, bitwise, as vertex_closest_points gives those vertices; for
//! callers that keep the others (a partial refit). Parallel over vertices; `progress` as there.
//! \pre every patch id in patches_of[v] for a listed v is < network.patches.size()
std::vector<VertexClosestPoint> closest_points_of_vertices(const SurfaceMesh& mesh, const std::vector<std::vector<std::size_t>>& patches_of,
                                                           const PatchNetwork& network, const std::vector<std::size_t>& vertices,
                                                           const ClosestPointOptions& options = deviation_projection(),
                                                           const std::function<void(double)>& progress = {});

//! Per mesh vertex, min over vertex_patches of the distance to that patch's surface (closest point,
//! SurfaceProjector). Parallel over vertices (TBB); the result does not depend on the thread count.
//! \throw InvalidInputError when `network` does not have one surface per patch of `input` or
//!        input.face_patch does not match the mesh.
std::vector<double> vertex_deviation(const SurfaceMesh& mesh, const FitInput& input, const PatchNetwork& network,
                                     const ClosestPointOptions& options = deviation_projection(),
                                     const std::function<void(double)>& progress = {});

//! How far the fitted surfaces come from the mesh.
struct SurfaceToMesh {
  double max = 0, rms = 0;          //!< over the samples
  std::size_t samples = 0;
  std::size_t worst_patch = 0;      //!< the patch of the farthest sample
  Vec3 worst_point = Vec3::Zero();  //!< the farthest sample
  std::vector<double> patch_max;    //!< per patch, its farthest sample's distance
};

//! Samples every patch of `network` on a grid of `samples_per_span` steps per knot span in u and
//! in v (the patch's boundary included) and measures each sample's distance to the closest point
//! of `mesh` (FaceGrid). Parallel over patches (TBB); the result does not depend on the thread count.
//! \pre the mesh has a face; samples_per_span >= 1
SurfaceToMesh surface_to_mesh(const SurfaceMesh& mesh, const PatchNetwork& network, int samples_per_span = 4);

}  // namespace meshfit
