#pragma once
// Internal to the layout module: the pieces split_patch and quadrangulate are made of (beside
// PatchLayout::split_curve). Patches are split along routes traced in their
// Tutte embedding in the cut mesh and mapped back onto the base mesh. Nothing here validates: the
// callers run the result through apply_edit.

#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "meshfit/layout/detail/disk_embedding.h"
#include "meshfit/layout/patch_layout.h"

namespace meshfit::detail {

//! Where the patch's side list has `c` as a side's start corner, or nothing.
std::optional<std::size_t> side_starting_at(const PatchLayout& layout, PatchId p, CornerId c);

//! Splits patch p along a new curve from corner a to corner b (both side starts of p; `path` runs
//! from a to b inside p). p keeps the part from a counter-clockwise to b and the new curve (b -> a)
//! closes it; a new patch gets the part from b to a. Returns (new patch, new curve).
std::pair<PatchId, CurveId> split_patch_along(PatchLayout& layout, PatchId p, CornerId a, CornerId b, std::vector<SurfacePoint> path);

//! Splits patch p around a new centre corner at `centre`: spoke i is a new curve from the centre to
//! ms[i] (side starts of p, counter-clockwise; `paths[i]` runs from the centre to ms[i]). Piece i is
//! bounded by p's sides from ms[i - 1] to ms[i] and the spokes i and i - 1; p keeps piece 0, the
//! others are new patches in order.
void split_patch_around(PatchLayout& layout, PatchId p, const SurfacePoint& centre, const std::vector<CornerId>& ms,
                        std::vector<std::vector<SurfacePoint>> paths);

//! Routes inside the patches of one cut of a layout: Tutte embedding of a patch's faces in the cut
//! mesh, straight segments in it, mapped back onto the base mesh (cut vertices are base vertices or
//! base edge points; crossings of cut edges inside a base face are dropped: within one base face the
//! chord between the entry and exit points stays in the same convex piece).
class PatchRouter {
 public:
  PatchRouter(const PatchLayout& layout, const CutLayout& cut);

  //! Embeds patch p; false when its faces do not form a disk with one boundary loop. Selects p for
  //! the searches below as well.
  bool embed(PatchId p);
  //! Selects patch p for the searches (search, search_centre, smoothed) without embedding it.
  void select(PatchId p) { embedded_ = p; }
  std::size_t n_faces(PatchId p) const { return faces_of_patch_[p.index()].size(); }
  //! The shortest path (A*) along cut-mesh edges from cut vertex `from` to cut vertex `to` through
  //! vertices inside the selected patch (on no curve) that are not `blocked`, as a base-mesh path
  //! with ends `from_point` / `to_point`; empty when there is none. The path's inner vertices are
  //! added to `blocked` when given, so later searches keep off it.
  std::vector<SurfacePoint> search(Vertex from, Vertex to, const SurfacePoint& from_point, const SurfacePoint& to_point,
                                   std::vector<char>* blocked = nullptr) const;
  //! Vertex-disjoint paths along cut-mesh edges from `centre` (a vertex inside the selected patch)
  //! to each of `targets` (cut vertices of its boundary, counter-clockwise; `target_points` their
  //! base points), one after the other, each keeping off the ones before (vertex-disjoint paths in
  //! a disk leave the centre in the boundary's order). A spoke hugging the boundary can shut a
  //! later one out: each spoke is tried first in turn. Path i runs from the centre to target i;
  //! empty when no order succeeds.
  std::vector<std::vector<SurfacePoint>> search_spokes(Vertex centre, const std::vector<Vertex>& targets,
                                                       const std::vector<SurfacePoint>& target_points) const;
  //! A vertex inside the selected patch minimizing the largest distance to `targets`; invalid if none.
  Vertex search_centre(const std::vector<Vertex>& targets) const;
  std::size_t n_cut_vertices() const { return base_point_.size(); }
  //! The cut-mesh vertex at a base point that is a corner or a point of a curve's snapped path; invalid if none.
  Vertex cut_vertex(const SurfacePoint& base_point) const;
  //! The base point of a cut-mesh vertex.
  const SurfacePoint& base_point(Vertex v) const { return base_point_[v.index()]; }
  //! Where a centre corner of the embedded patch goes: the vertex inside it (a base vertex on no
  //! curve) whose image is nearest the centroid of the images of `targets`; when the patch has no
  //! inner vertex, the middle of an inner cut edge lying on a base edge (a base edge point). Nothing
  //! when there is neither. `cut_point` is the centre in the cut mesh, `point` on the base mesh.
  struct Centre {
    SurfacePoint cut_point, point;
  };
  std::optional<Centre> centre(const std::vector<Vertex>& targets) const;
  //! The base-mesh path of the straight segment from cut vertex `from` to the cut-mesh point `to`
  //! in the embedded patch, ends given as `from_point` / `to_point`. Empty when the trace fails or
  //! touches the patch's boundary away from its ends.
  std::vector<SurfacePoint> route(Vertex from, const SurfacePoint& to, const SurfacePoint& from_point, const SurfacePoint& to_point) const;
  //! The paper's smoothing (§2.3) of `path` (a route from cut vertex `from` to cut vertex `to`):
  //! the intersection of the patch with the plane through its ends and its middle point (or, when
  //! that plane is nearly the surface's tangent plane, the normal section through its ends),
  //! walked in the cut mesh. Empty when the plane curve leaves the patch, touches its boundary or
  //! is more than `max_length_ratio` times as long as `path`.
  std::vector<SurfacePoint> smoothed(Vertex from, Vertex to, const std::vector<SurfacePoint>& path, double max_length_ratio) const;

 private:
  std::optional<SurfacePoint> to_base(const SurfacePoint& q) const;
  std::vector<SurfacePoint> to_base_path(const std::vector<SurfacePoint>& traced, const SurfacePoint& from_point,
                                         const SurfacePoint& to_point) const;
  const PatchLayout& layout_;
  const CutLayout& cut_;
  std::vector<SurfacePoint> base_point_;                      // per cut vertex
  std::vector<char> on_curve_;                                // per cut vertex
  std::map<std::pair<std::int32_t, double>, Vertex> at_edge_point_;  // (base edge, canonical t) -> cut vertex
  std::vector<std::vector<Face>> faces_of_patch_;
  DiskEmbedding embedding_;
  PatchId embedded_;
  // A* state reused between searches (only the touched entries are reset).
  mutable std::vector<double> dist_;
  mutable std::vector<std::int32_t> parent_;
  mutable std::vector<std::int32_t> touched_;
};

}  // namespace meshfit::detail
