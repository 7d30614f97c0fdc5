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

//! What a route drawn along mesh edges inside a region may not touch: the base vertices on the
//! curves that keep their place and the base edges they cross inside, and the mesh boundary's
//! vertices. Their union bounds the region of the patches between them, so a path along edges
//! that avoids them stays in the region it starts in.
struct Barriers {
  std::vector<char> vertex;  //!< per base vertex
  std::vector<char> edge;    //!< per base edge
};
//! The barriers of every live curve of `layout` except `rerouted`.
Barriers barriers_of(const PatchLayout& layout, std::span<const CurveId> rerouted);

//! Per base vertex, 1 when it is not barred and every face of the cut mesh around it lies in one
//! of `patches`: where a corner or a curve of those patches may go.
std::vector<char> vertices_inside(const PatchLayout& layout, const CutLayout& cut, std::span<const PatchId> patches,
                                  const Barriers& barriers);

//! The shortest path along mesh edges from a to b over vertices and edges that are not barred
//! (the ends may be; an end inside an edge is joined to that edge's ends), the paper's local
//! modification (§2.4) of the curves of a region. Its inner vertices are barred afterwards, so
//! the next path keeps off it. Empty when there is none. Ties go to the lower vertex index.
std::vector<SurfacePoint> shortest_inside(const SurfaceMesh& mesh, const SurfacePoint& a, const SurfacePoint& b, Barriers& barriers);

//! Bars the points of `points`: their vertices, and the edges their edge points lie on.
void bar_points(const SurfaceMesh& mesh, std::span<const SurfacePoint> points, Barriers& barriers);

//! Where a new route to the end of `old` (a curve's path, the end last) may join it, keeping the
//! old path's part from there into the end (through the gap the curves beside it leave at the end:
//! plane-walked curves often leave a corner through one face, with no mesh edge between them):
//! the point of `old` nearest that end (the end excluded) that is a vertex in `inside` and not
//! barred, or a point inside an edge with such a vertex on one of the edge's faces (`via`, the
//! nearest one, which the new route then ends at, crossing that face to the point).
struct Joint {
  std::size_t index;  //!< of the point of `old` kept from
  Vertex via;         //!< where the new route ends: old[index] itself when that is a vertex
};
std::optional<Joint> joining_point(const SurfaceMesh& mesh, const std::vector<SurfacePoint>& old, const std::vector<char>& inside,
                                   const Barriers& barriers);

//! A refusal of a routing edit in the user's terms: the validator's and the cut's reasons (crossing
//! curves, patches folding over) and the routing's (no plane reaching an end) said as what the
//! edit would do, with the place when the message names one ("two curves would cross at (x, y, z)").
std::string user_reason(const SurfaceMesh& mesh, const std::string& internal);

//! user_reason's text and the place it names (the face's centroid, or the position the message gives).
struct UserReason {
  std::string text;
  std::optional<Vec3> place;
};
UserReason user_refusal(const SurfaceMesh& mesh, const std::string& internal);

//! Appends `more` to `path`, without repeating the point where they join.
void append_path(const SurfaceMesh& mesh, std::vector<SurfacePoint>& path, const std::vector<SurfacePoint>& more);

//! "(x, y, z)" of a surface point.
std::string point_text(const SurfaceMesh& mesh, const SurfacePoint& p);

}  // namespace meshfit::detail
