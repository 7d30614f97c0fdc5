#pragma once
// Internal to the layout module: Tutte's embedding of a disk-shaped region of a mesh in the unit
// disk, and straight segments in it traced back onto the mesh. Routes built this way cannot fail
// to stay inside the region, and segments from one point to distinct boundary points meet only
// there (the region's image is convex). Used by the rough layout (tiles of the base mesh) and by
// splitting patches (patches of the cut mesh).

#include <functional>
#include <vector>

#include "meshfit/core/types.h"
#include "meshfit/mesh/surface_mesh.h"
#include "meshfit/mesh/surface_point.h"

namespace meshfit::detail {

class DiskEmbedding {
 public:
  explicit DiskEmbedding(const SurfaceMesh& mesh);

  //! Embeds the region made of `faces` (exactly the faces for which `inside` holds): its boundary
  //! loop on the unit circle by arc length, every inner vertex at the average of its neighbours.
  //! Returns false (and embeds nothing) when the boundary is not one simple loop.
  bool embed(const std::vector<Face>& faces, const std::function<bool(Face)>& inside);

  bool contains(Vertex v) const { return in_region_[v.index()] != 0; }
  //! Whether v is on the region's boundary loop (valid after a successful embed).
  bool on_boundary(Vertex v) const { return contains(v) && slot_[v.index()] == -2; }
  const Vec2& uv(Vertex v) const { return uv_[v.index()]; }
  //! The image of a vertex or edge point of the region.
  Vec2 uv(const SurfacePoint& p) const;
  //! The region's vertices, and those inside it (not on its boundary).
  const std::vector<Vertex>& vertices() const { return vertices_; }
  const std::vector<Vertex>& inner_vertices() const { return inner_; }

  //! The straight segment from `from`'s image to `to`'s image traced on the mesh through faces for
  //! which `allowed` holds (walk_zero_set); empty when the walk fails.
  std::vector<SurfacePoint> trace(Vertex from, const SurfacePoint& to, const std::function<bool(Face)>& allowed) const;

 private:
  const SurfaceMesh& m_;
  std::vector<Vec2> uv_;            // per vertex, its place in the embedding of the current region
  std::vector<char> in_region_;     // per vertex, whether it belongs to that region
  std::vector<std::int32_t> slot_;  // per vertex: -2 on the boundary, else its row among the inner vertices
  std::vector<Vertex> vertices_, inner_;
};

}  // namespace meshfit::detail
