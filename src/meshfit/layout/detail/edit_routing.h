#pragma once
// Internal to the layout module: what the curve-routing edits (move_corner, reroute_curve,
// replace_segment) share — where a corner is, snapping a 3D position to the mesh, the faces of a
// set of patches, and walking a plane between two points inside them.

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "meshfit/layout/patch_layout.h"

namespace meshfit::detail {

//! The corner's point on the base mesh. Edit code reaches corners only through these two.
inline SurfacePoint corner_point(const PatchLayout& layout, CornerId c) { return layout.corner(c).point; }
inline void set_corner_point(PatchLayout& layout, CornerId c, const SurfacePoint& p) { layout.move_corner(c, p); }

//! Where a 3D position lands on the mesh: the closest point (snap_corners, with its default
//! tolerance), the face holding it, and that face's vertex nearest to it.
struct MeshTarget {
  Vec3 closest;
  Face face;
  Vertex vertex;
};
//! \throw InvalidInputError "<what>: ..." when p is farther from the mesh than the snap tolerance.
MeshTarget snap_to_mesh(const SurfaceMesh& mesh, const Vec3& p, const std::string& what);

//! Per base face, 1 when a face of the cut mesh lying in it belongs to one of `patches`.
std::vector<char> base_faces_of(const PatchLayout& layout, const CutLayout& cut, std::span<const PatchId> patches);

//! The closest point to p on the allowed faces (nothing when none is allowed).
std::optional<Vec3> closest_on_faces(const SurfaceMesh& mesh, const std::vector<char>& allowed, const Vec3& p);

using Plane = std::pair<Vec3, Vec3>;  //!< a point on it and its unit normal

//! The unit surface normal at p: the area-weighted mean over the faces containing it (zero if they are degenerate).
Vec3 normal_at(const SurfaceMesh& mesh, const SurfacePoint& p);

//! The normal section through a and b: the plane through both containing the mean of the surface
//! normals at them (area-weighted over the faces containing each). Nothing when degenerate.
std::optional<Plane> normal_section(const SurfaceMesh& mesh, const SurfacePoint& a, const SurfacePoint& b);

//! A plane to try and what it is, for messages ("the plane through the new position and corners 2 and 5").
struct CandidatePlane {
  std::optional<Plane> plane;  //!< nothing: degenerate
  std::string name;
};

//! Walks from a to b along the first candidate plane whose intersection with the mesh reaches b
//! without leaving the allowed faces (of the two ways the plane leaves a, each is tried); the
//! points are snapped as the cut will snap them (snap_path). A candidate that is degenerate or
//! nearly tangent to the surface at a or b (on a flat region: the surface's own plane) is skipped.
//! \throw TopologyError "<what>: ..." giving every candidate's failure when none reaches b.
std::vector<SurfacePoint> route_on_planes(const SurfaceMesh& mesh, const SurfacePoint& a, const SurfacePoint& b,
                                          const std::vector<CandidatePlane>& planes, const std::vector<char>& allowed,
                                          const std::string& what);

//! Appends `more` to `path`, without repeating the point where they join.
void append_path(const SurfaceMesh& mesh, std::vector<SurfacePoint>& path, const std::vector<SurfacePoint>& more);

//! "(x, y, z)" of a surface point.
std::string point_text(const SurfaceMesh& mesh, const SurfacePoint& p);

}  // namespace meshfit::detail
