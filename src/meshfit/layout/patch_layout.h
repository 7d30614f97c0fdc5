#pragma once
//! \file
//! PatchLayout: the patch graph of paper §2.3–2.4 on top of a mesh. Corners are mesh vertices or
//! points inside mesh edges (where a curve was split), curves are paths on the mesh between two corners, patches are disks bounded by 3 or 4 curves
//! in counter-clockwise order. Winged-edge style: every curve knows the patches on its two sides
//! and its predecessor and successor around each of them.
//!
//! The layout is defined on the *base* mesh (the mesh as read): every curve is a sequence of
//! surface points of the base mesh (vertices, or points inside its edges), so it can be stored and
//! edited independently of any cutting. `cut()` derives the *cut mesh*, in which every curve is a
//! chain of edges and every face lies in exactly one patch.
//!
//! Ids are stable: removing an element leaves a hole (`alive == false`), new elements get new ids.

#include <memory>
#include <string>
#include <vector>

#include "meshfit/core/types.h"
#include "meshfit/mesh/surface_mesh.h"
#include "meshfit/mesh/surface_point.h"

namespace meshfit {

struct CornerTag {};
struct CurveTag {};
struct PatchTag {};
using CornerId = Id<CornerTag>;
using CurveId = Id<CurveTag>;
using PatchId = Id<PatchTag>;

struct LayoutCorner {
  //! A base-mesh vertex (cut-mesh vertices keep base indices) or a point inside a base edge, never
  //! inside a face; edge points are kept in canonical form (canonical_point). The curves ending at
  //! the corner start or end with this point (same_point).
  SurfacePoint point;
  bool alive = true;
};

//! One side of a patch: a curve, traversed forward (start to end) or backward.
struct PatchSide {
  CurveId curve;
  bool forward = true;
  bool operator==(const PatchSide&) const = default;
};

struct Curve {
  CornerId start, end;
  //! The path on the base mesh from start's point to end's point: consecutive points share a face.
  std::vector<SurfacePoint> path;
  //! The patch on the left of the curve walked from start to end (the surface's orientation), and
  //! on the right; `right` is invalid for a curve on the mesh boundary (the outside is on its right).
  PatchId left, right;
  //! Winged edge: the sides before and after this curve in the counter-clockwise boundary of the
  //! left and the right patch.
  CurveId left_prev, left_next, right_prev, right_next;
  bool alive = true;
  bool on_mesh_boundary() const { return !right.valid(); }
};

struct Patch {
  std::vector<PatchSide> sides;  //!< 3 or 4, counter-clockwise seen from outside
  bool alive = true;
  bool is_triangle() const { return sides.size() == 3; }
  bool is_quad() const { return sides.size() == 4; }
  //! The index in `sides` of the side along curve k. \pre one side is.
  std::size_t side_along(CurveId k) const {
    std::size_t i = 0;
    while (sides[i].curve != k) ++i;
    return i;
  }
};

//! The cut mesh derived from a layout.
struct CutLayout {
  SurfaceMesh mesh;                            //!< base vertices first (same indices), then new ones on base edges
  std::vector<Face> face_origin;               //!< per cut face, the base face it lies in (ascending: cut_mesh's order)
  std::vector<PatchId> face_patch;             //!< per cut face, its patch
  std::vector<std::vector<Vertex>> curve_vertices;  //!< per curve id, its chain of cut-mesh vertices (empty if dead)
  //! The area-weighted centroid of patch p's faces (in space, not on the surface); the origin when
  //! it has no area.
  Vec3 patch_centroid(PatchId p) const;
};

//! The three tables of a layout, indexed by id. Stored as given by `PatchLayout::adopt`; otherwise
//! changed only through PatchLayout's mutators.
struct LayoutTables {
  std::vector<LayoutCorner> corners;
  std::vector<Curve> curves;
  std::vector<Patch> patches;
};

//! The part of a curve split by `PatchLayout::split_curve`.
struct CurveSplit {
  CornerId corner;  //!< the new corner between the two parts
  CurveId second;   //!< the new curve from the corner to the old end
};

//! A layout's connectivity is reached through its read accessors and changed only through its
//! mutators, which keep these invariants on every layout they are given in a consistent state:
//! - a curve's `left` (`right`) is the live patch that has it as a forward (backward) side, or
//!   invalid when there is none;
//! - a curve's wings are its neighbours in that patch's side list (what `update_wings` derives);
//! - a live patch's sides form a closed chain of live curves (each side ends where the next
//!   starts) and no two live patches claim the same side of a curve;
//! - a live curve runs between live corners.
//! A mutator that would break one throws InternalError and leaves the layout unchanged. What the
//! mutators do not keep (3 or 4 sides, disk patches, paths that meet their corners and do not
//! cross, every face in a patch) is `validate_layout`'s to check.
class PatchLayout {
 public:
  PatchLayout() = default;
  explicit PatchLayout(std::shared_ptr<const SurfaceMesh> base) : base_(std::move(base)) {}
  //! A layout with `tables` exactly as given (a stored layout): nothing is checked or derived, so
  //! `validate_layout` says whether they are consistent. Corner points are kept as given.
  static PatchLayout adopt(std::shared_ptr<const SurfaceMesh> base, LayoutTables tables);

  const SurfaceMesh& base() const { return *base_; }
  const std::shared_ptr<const SurfaceMesh>& base_ptr() const { return base_; }

  const std::vector<LayoutCorner>& corners() const { return tables_.corners; }
  const std::vector<Curve>& curves() const { return tables_.curves; }
  const std::vector<Patch>& patches() const { return tables_.patches; }
  const LayoutTables& tables() const { return tables_; }

  const LayoutCorner& corner(CornerId c) const { return tables_.corners[c.index()]; }
  const Curve& curve(CurveId k) const { return tables_.curves[k.index()]; }
  const Patch& patch(PatchId p) const { return tables_.patches[p.index()]; }

  //! The user's corner points (paper §2.1) the layout was segmented with, as points on the mesh;
  //! kept so that adding or removing one can find its corner or segment the whole mesh again
  //! (see edit_user_corners.h). Empty for a layout made without them.
  std::vector<Vec3> user_corners;

  //! A new corner at `p` (stored in canonical form).
  CornerId add_corner(const SurfacePoint& p);
  CornerId add_corner(Vertex v) { return add_corner(SurfacePoint::at_vertex(v)); }
  //! Moves live corner c to `p` (canonical form). The curves ending at c keep their paths: the
  //! caller routes them anew with `set_path`.
  void move_corner(CornerId c, const SurfacePoint& p);
  //! Removes live corner c. \pre no live curve starts or ends at c.
  void remove_corner(CornerId c);

  //! A new curve from live corner `start` to live corner `end`, side of no patch yet.
  CurveId add_curve(CornerId start, CornerId end, std::vector<SurfacePoint> path);
  //! Replaces live curve k's path; its corners and patches stay.
  void set_path(CurveId k, std::vector<SurfacePoint> path);
  //! Splits live curve k at its path point `index` (0 < index < path.size() - 1): a new corner
  //! there; k keeps the part from its start to the corner, a new curve runs from the corner to k's
  //! old end, and the patches beside k list the two parts in k's place (so each gains a side).
  CurveSplit split_curve(CurveId k, std::size_t index);
  //! Removes live curve k. \pre no live patch has it as a side.
  void remove_curve(CurveId k);

  //! A new patch with the given sides, which become its curves' left (forward) or right (backward)
  //! patch. \pre the sides are free (see the class invariants).
  PatchId add_patch(std::vector<PatchSide> sides);
  //! Replaces live patch p's sides: the curves it no longer has lose it, the new ones gain it.
  void set_sides(PatchId p, std::vector<PatchSide> sides);
  //! Removes live patch p: its curves lose it on that side.
  void remove_patch(PatchId p);

  //! Recomputes every curve's winged-edge pointers (left/right prev/next) from the live patches'
  //! side lists; pointers no live patch supports become invalid. `left`/`right` are left as they
  //! are. The mutators keep the pointers current; this relinks an adopted layout.
  void update_wings();

  std::size_t n_alive_patches() const;
  std::size_t n_alive_curves() const;
  std::size_t n_alive_corners() const;

  //! The corner at the start of a side as the patch walks it.
  CornerId side_start(const PatchSide& s) const { return s.forward ? curve(s.curve).start : curve(s.curve).end; }
  CornerId side_end(const PatchSide& s) const { return s.forward ? curve(s.curve).end : curve(s.curve).start; }

  //! Cuts the base mesh along every live curve and assigns every face to its patch (by flood fill
  //! from the faces on the left/right of each curve, bounded by the curves).
  //! \throw TopologyError when a curve path is broken or the curves do not enclose the patches.
  CutLayout cut() const;

 private:
  Curve& live_curve(CurveId k, const char* operation);
  Patch& live_patch(PatchId p, const char* operation);
  LayoutCorner& live_corner(CornerId c, const char* operation);
  //! Checks that `sides` may become the sides of patch `p` (closed chain of live curves, each side
  //! free or already p's).
  void check_sides(PatchId p, const std::vector<PatchSide>& sides, const char* operation) const;
  //! Makes p the patch of its sides' curves and sets their wings on that side.
  void attach(PatchId p);
  //! Undoes `attach` for the sides of p that name p.
  void detach(PatchId p);

  std::shared_ptr<const SurfaceMesh> base_;
  LayoutTables tables_;
};

//! One failed invariant of a layout.
struct LayoutViolation {
  std::string message;
};

//! Checks every invariant: patches are disks bounded by 3 or 4 curves in counter-clockwise order;
//! curves are simple and pairwise disjoint except at shared corners; each interior curve has two
//! patches, each mesh-boundary curve one and lies on the boundary; every face is in exactly one
//! patch; corners match curve ends; winged-edge pointers agree with the patches.
//! Returns nothing when the layout is valid. `cut` is `layout.cut()` if already computed.
//! Without `cut`, the checks that need the cut mesh cut it themselves (they do not need the
//! faces' assignment to patches, so they still say what is wrong when `cut()` would throw).
std::vector<LayoutViolation> validate_layout(const PatchLayout& layout, const CutLayout* cut = nullptr);

//! `validate_layout`, throwing when anything is wrong.
//! \throw TopologyError listing every violation, one per line.
void validate_layout_or_throw(const PatchLayout& layout, const CutLayout* cut = nullptr);

}  // namespace meshfit
