#include "meshfit/layout/edit_user_corners.h"

#include <algorithm>
#include <limits>
#include <optional>

#include "meshfit/layout/detail/curve_cut.h"
#include "meshfit/layout/detail/edit_routing.h"
#include "meshfit/layout/detail/patch_surgery.h"
#include "meshfit/layout/refine_layout.h"
#include "meshfit/segmentation/corners.h"

namespace meshfit {
namespace {

//! The largest number of patches a new corner takes over: the cavity of a Delaunay insertion has
//! about six triangles; this bound keeps a degenerate layout's edit local.
constexpr std::size_t max_region_patches = 16;

std::string patch_list(const std::vector<PatchId>& ps) {
  std::string s;
  for (PatchId p : ps) s += (s.empty() ? "" : ", ") + std::to_string(p.value());
  return s;
}

//! How the new curves of a region are drawn: straight lines in its Tutte embedding (which on a
//! coarse mesh can share a face and touch), or vertex-disjoint shortest paths along mesh edges
//! (which cannot touch); each then smoothed as the paper's §2.3 (the plane through its ends and
//! middle, where that stays in the region and is not much longer), or not. Tried in this order
//! until the result is valid.
struct Routing {
  bool straight = true;
  bool smooth = true;
};
constexpr Routing routings[] = {{true, true}, {true, false}, {false, true}, {false, false}};
//! A smoothed curve may be at most this many times as long as the route it smooths (split_patch's bound).
constexpr double max_smoothed_length_ratio = 1.2;

//! The patch on the other side of a side of a patch (invalid on the mesh boundary).
PatchId across(const PatchLayout& l, const PatchSide& s) {
  const Curve& k = l.curve(s.curve);
  return s.forward ? k.right : k.left;
}

//! A set of patches seen as one region.
struct Region {
  std::vector<PatchSide> loop;      //!< its boundary, counter-clockwise, from the first patch's first boundary side
  std::vector<CurveId> inner;       //!< the curves with the region on both sides, ascending
};

//! The region of `patches` (ascending, the first kept) when it is a disk whose boundary is one
//! loop through distinct corners and every corner of its patches lies on that loop, except
//! `inner_corner` (invalid: none), which must lie inside.
std::optional<Region> region_of(const PatchLayout& l, const std::vector<PatchId>& patches, CornerId inner_corner) {
  std::vector<char> in(l.patches().size(), 0);
  for (PatchId p : patches) in[p.index()] = 1;
  Region r;
  std::vector<PatchSide> boundary;
  for (PatchId p : patches)
    for (const PatchSide& s : l.patch(p).sides) {
      const PatchId o = across(l, s);
      if (o.valid() && in[o.index()]) r.inner.push_back(s.curve);
      else boundary.push_back(s);
    }
  std::sort(r.inner.begin(), r.inner.end());
  r.inner.erase(std::unique(r.inner.begin(), r.inner.end()), r.inner.end());
  if (boundary.size() < 3) return std::nullopt;
  // Each boundary corner starts exactly one boundary side.
  std::vector<int> starting(l.corners().size(), -1);
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    int& at = starting[l.side_start(boundary[i]).index()];
    if (at >= 0) return std::nullopt;
    at = static_cast<int>(i);
  }
  std::size_t i = 0;
  do {
    r.loop.push_back(boundary[i]);
    const int next = starting[l.side_end(boundary[i]).index()];
    if (next < 0) return std::nullopt;
    i = static_cast<std::size_t>(next);
  } while (i != 0 && r.loop.size() <= boundary.size());
  if (r.loop.size() != boundary.size()) return std::nullopt;
  // No other corner inside; the one removed inside, not on the loop.
  std::vector<CornerId> corners;
  for (PatchId p : patches)
    for (const PatchSide& s : l.patch(p).sides) corners.push_back(l.side_start(s));
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  for (CornerId c : corners)
    if (starting[c.index()] < 0 && c != inner_corner) return std::nullopt;
  if (inner_corner.valid() && starting[inner_corner.index()] >= 0) return std::nullopt;
  // A disk: V - E + F = 1.
  const auto v = static_cast<long>(r.loop.size() + (inner_corner.valid() ? 1 : 0));
  const auto e = static_cast<long>(r.loop.size() + r.inner.size());
  if (v - e + static_cast<long>(patches.size()) != 1) return std::nullopt;
  return r;
}

//! The curves of a region: its loop's and the inner ones.
std::vector<CurveId> curves_of(const Region& r) {
  std::vector<CurveId> ks = r.inner;
  for (const PatchSide& s : r.loop) ks.push_back(s.curve);
  std::sort(ks.begin(), ks.end());
  ks.erase(std::unique(ks.begin(), ks.end()), ks.end());
  return ks;
}

//! Refinement passes around a region whose curves have no room on the mesh.
constexpr int max_refinements = 2;

//! Runs `local(layout, routing, curves)` as a transactional edit with each routing in turn, then
//! (when `local` named the region's curves) on the layout moved onto a mesh refined around them,
//! up to max_refinements times. Returns whether it succeeded (`layout` is then the result, on the
//! refined mesh when one was needed); else `why` is the first refusal and `layout` is unchanged.
template <class Local>
bool edit_locally(PatchLayout& layout, const char* op, Local&& local, std::string& why) {
  PatchLayout finer;
  for (int pass = 0; pass <= max_refinements; ++pass) {
    PatchLayout& on = pass == 0 ? layout : finer;
    std::vector<CurveId> curves;
    for (const Routing routing : routings) try {
        apply_edit(on, op, [&](PatchLayout& l) { local(l, routing, curves); });
        if (pass > 0) layout = std::move(finer);
        return true;
      } catch (const EditRefused& e) {
        if (why.empty()) why = e.what();
      }
    if (curves.empty() || pass == max_refinements) break;
    try {
      finer = refine_layout_mesh(on, curves);
    } catch (const TopologyError&) {
      break;
    }
  }
  return false;
}

//! Makes the region one patch (the first of `patches`) bounded by its loop: the other patches, the
//! inner curves and `inner_corner` are removed. The result may have any number of sides; the
//! caller splits it again before the edit is validated.
PatchId merge_region(PatchLayout& l, const std::vector<PatchId>& patches, const Region& r, CornerId inner_corner) {
  for (std::size_t i = 1; i < patches.size(); ++i) l.remove_patch(patches[i]);
  l.set_sides(patches[0], r.loop);
  for (CurveId k : r.inner) l.remove_curve(k);
  if (inner_corner.valid()) l.remove_corner(inner_corner);
  return patches[0];
}

//! The live patches made since the layout had `n_before` patches, and `reused` (ascending).
std::vector<PatchId> made_since(const PatchLayout& l, std::size_t n_before, PatchId reused) {
  std::vector<PatchId> out{reused};
  for (std::size_t p = n_before; p < l.patches().size(); ++p)
    if (l.patches()[p].alive) out.push_back(PatchId(p));
  return out;
}

//! Whether the new corner at `p` takes over patch q: q's centre (its faces' centroid) is nearer to
//! p than q's corners are to it on average (the geodesic circumcircle test, in space).
bool takes_over(const PatchLayout& l, const CutLayout& cut, PatchId q, const Vec3& p) {
  const Vec3 centre = cut.patch_centroid(q);
  double radius = 0;
  const auto& sides = l.patch(q).sides;
  for (const PatchSide& s : sides) radius += (l.corner(l.side_start(s)).point.position(l.base()) - centre).norm();
  radius /= static_cast<double>(sides.size());
  return (p - centre).norm() < radius;
}

//! The local add_corner on `l` (inside apply_edit): the corner at the vertex of `target.face`
//! nearest to the point.
UserCornerEdit add_locally(PatchLayout& l, const detail::MeshTarget& target, Routing routing, std::vector<CurveId>& region_curves) {
  const SurfaceMesh& m = l.base();
  const CutLayout cut = l.cut();
  std::vector<char> is_corner(m.n_vertices(), 0);
  for (const LayoutCorner& c : l.corners())
    if (c.alive && c.point.is_vertex()) is_corner[c.point.vertex.index()] = 1;
  std::array<Vertex, 3> vs = m.vertices(target.face);
  std::stable_sort(vs.begin(), vs.end(), [&](Vertex a, Vertex b) {
    return (m.position(a) - target.closest).squaredNorm() < (m.position(b) - target.closest).squaredNorm();
  });
  Vertex v;
  for (Vertex x : vs)
    if (!is_corner[x.index()] && !m.is_boundary(x)) {
      v = x;
      break;
    }
  if (!v.valid()) {
    if (std::all_of(vs.begin(), vs.end(), [&](Vertex x) { return is_corner[x.index()]; }))
      throw InvalidInputError("add_corner: every vertex of face " + std::to_string(target.face.value()) + " at " +
                              detail::format_position(target.closest) + " is a corner already");
    throw TopologyError("the new corner would lie on the mesh boundary, at face " + std::to_string(target.face.value()));
  }
  // The patches around v (its curves, when it is on one, go with them), with their neighbours
  // until they form a disk, then the neighbours the corner takes over.
  std::vector<PatchId> patches;
  cut.mesh.for_each_outgoing(v, [&](Halfedge h) { patches.push_back(cut.face_patch[cut.mesh.face(h).index()]); });
  std::sort(patches.begin(), patches.end());
  patches.erase(std::unique(patches.begin(), patches.end()), patches.end());
  std::optional<Region> region = region_of(l, patches, CornerId());
  while (!region && patches.size() < max_region_patches) {
    const std::size_t before = patches.size();
    for (std::size_t i = 0; i < before; ++i)
      for (const PatchSide& s : l.patch(patches[i]).sides)
        if (const PatchId q = across(l, s); q.valid()) patches.push_back(q);
    std::sort(patches.begin(), patches.end());
    patches.erase(std::unique(patches.begin(), patches.end()), patches.end());
    if (patches.size() == before) break;
    region = region_of(l, patches, CornerId());
  }
  if (!region)
    throw TopologyError("the patches around vertex " + std::to_string(v.value()) + " (" + patch_list(patches) + ") do not form a disk");
  // No more corners around the region than curves can leave v along distinct edges.
  const std::size_t max_corners = cut.mesh.valence(v);
  for (bool grown = true; grown && patches.size() < max_region_patches;) {
    grown = false;
    for (const PatchSide& s : region->loop) {
      const PatchId q = across(l, s);
      if (!q.valid() || std::binary_search(patches.begin(), patches.end(), q) || !takes_over(l, cut, q, target.closest)) continue;
      std::vector<PatchId> more = patches;
      more.insert(std::upper_bound(more.begin(), more.end(), q), q);
      if (std::optional<Region> r = region_of(l, more, CornerId()); r && r->loop.size() <= max_corners) {
        patches = std::move(more);
        region = std::move(r);
        grown = true;
        break;
      }
    }
  }
  region_curves = curves_of(*region);
  UserCornerEdit result;
  result.replaced = patches;
  const std::size_t n_before = l.patches().size();
  const PatchId merged = merge_region(l, patches, *region, CornerId());
  const CutLayout merged_cut = l.cut();
  detail::PatchRouter router(l, merged_cut);
  if (!router.embed(merged)) throw TopologyError("patches " + patch_list(patches) + " together are not a disk with one boundary loop");
  const SurfacePoint centre = SurfacePoint::at_vertex(v);
  std::vector<CornerId> ms;
  std::vector<Vertex> targets;
  std::vector<SurfacePoint> target_points;
  // From the end of the loop's first side: the first piece, which keeps the merged patch's id, is
  // bounded by that side, so removing the corner again gives the region back side for side.
  for (std::size_t i = 0; i < region->loop.size(); ++i) {
    const PatchSide& s = region->loop[(i + 1) % region->loop.size()];
    ms.push_back(l.side_start(s));
    target_points.push_back(l.corner(ms.back()).point);
    targets.push_back(router.cut_vertex(target_points.back()));
  }
  std::vector<std::vector<SurfacePoint>> spokes;
  if (routing.straight) {
    for (std::size_t i = 0; i < ms.size() && spokes.size() == i; ++i) {
      // Traced from the boundary corner to the centre, then reversed (as the router traces).
      std::vector<SurfacePoint> spoke = router.route(targets[i], centre, target_points[i], centre);
      std::reverse(spoke.begin(), spoke.end());
      if (!spoke.empty()) spokes.push_back(std::move(spoke));
    }
  } else {
    spokes = router.search_spokes(v, targets, target_points);
  }
  if (spokes.size() != ms.size())
    throw TopologyError("no routes from the new corner at " + detail::format_position(m.position(v)) + " to the " +
                        std::to_string(ms.size()) + " corners around patches " + patch_list(patches));
  if (routing.smooth)
    for (std::size_t i = 0; i < ms.size(); ++i)
      if (std::vector<SurfacePoint> smooth = router.smoothed(v, targets[i], spokes[i], max_smoothed_length_ratio); !smooth.empty())
        spokes[i] = std::move(smooth);
  const std::size_t n_corners = l.corners().size();
  detail::split_patch_around(l, merged, centre, ms, std::move(spokes));
  result.corner = CornerId(n_corners);
  result.rebuilt = made_since(l, n_before, merged);
  return result;
}

//! The local remove_corner of layout corner c on `l` (inside apply_edit).
UserCornerEdit remove_locally(PatchLayout& l, CornerId c, Routing routing, std::vector<CurveId>& region_curves) {
  const SurfaceMesh& m = l.base();
  const SurfacePoint at = l.corner(c).point;
  std::vector<PatchId> patches;
  for (const Curve& k : l.curves()) {
    if (!k.alive || (k.start != c && k.end != c)) continue;
    for (PatchId p : {k.left, k.right})
      if (p.valid()) patches.push_back(p);
    if (!k.right.valid()) throw TopologyError("corner " + std::to_string(c.value()) + " lies on the mesh boundary");
  }
  std::sort(patches.begin(), patches.end());
  patches.erase(std::unique(patches.begin(), patches.end()), patches.end());
  const std::optional<Region> region = region_of(l, patches, c);
  if (!region)
    throw TopologyError("the patches around corner " + std::to_string(c.value()) + " (" + patch_list(patches) + ") do not form a disk");
  region_curves = curves_of(*region);
  UserCornerEdit result;
  result.corner = c;
  result.replaced = patches;
  const std::size_t n_before = l.patches().size();
  PatchId rest = merge_region(l, patches, *region, c);
  // Quads cut off along the shortest diagonal that spans three sides, until at most four are left.
  while (l.patch(rest).sides.size() > 4) {
    const CutLayout cut = l.cut();
    detail::PatchRouter router(l, cut);
    if (!router.embed(rest)) throw TopologyError("the patches around " + detail::format_position(at.position(m)) + " are not a disk");
    const auto sides = l.patch(rest).sides;
    const std::size_t n = sides.size();
    std::optional<std::size_t> best;
    std::vector<SurfacePoint> best_path;
    double best_length = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const SurfacePoint &a = l.corner(l.side_start(sides[i])).point, &b = l.corner(l.side_start(sides[(i + 3) % n])).point;
      const Vertex va = router.cut_vertex(a), vb = router.cut_vertex(b);
      std::vector<SurfacePoint> path = routing.straight ? router.route(va, SurfacePoint::at_vertex(vb), a, b) : router.search(va, vb, a, b);
      if (path.empty()) continue;
      if (routing.smooth)
        if (std::vector<SurfacePoint> smooth = router.smoothed(va, vb, path, max_smoothed_length_ratio); !smooth.empty()) path = std::move(smooth);
      if (const double length = path_length(m, path); length < best_length) {
        best_length = length;
        best = i;
        best_path = std::move(path);
      }
    }
    if (!best)
      throw TopologyError("no route for a curve across the " + std::to_string(n) + " patches' region around " +
                          detail::format_position(at.position(m)));
    rest = detail::split_patch_along(l, rest, l.side_start(sides[*best]), l.side_start(sides[(*best + 3) % n]), std::move(best_path)).first;
  }
  result.rebuilt = made_since(l, n_before, patches.front());
  return result;
}

void segment_again(PatchLayout& layout, std::vector<Vec3> user_corners, const SegmentLayoutOptions& options, const char* op,
                   SegmentedLayout* segmentation) {
  SegmentLayoutOptions o = options;
  o.tiles.corners.clear();
  for (std::size_t i = 0; i < user_corners.size(); ++i) o.tiles.corners.push_back({user_corners[i], std::string(op) + ": user corner " + std::to_string(i)});
  SegmentedLayout segmented;
  apply_edit(layout, op, [&](PatchLayout& l) {
    segmented = segment_layout(l.base_ptr(), o);
    l = std::move(segmented.rough.layout);
    l.user_corners = std::move(user_corners);
  });
  if (segmentation) *segmentation = std::move(segmented);
}

//! How far from a user corner's point its layout corner may be, and a click that names the user
//! corner from it: 1% of the mesh's size, or on a coarse mesh twice the longest edge of the face
//! the point lies on (the segmentation puts the corner at a vertex of its tile near the point).
double user_corner_reach(const SurfaceMesh& mesh, const std::optional<Face>& face) {
  double reach = 0.01 * mesh.bounding_box().diagonal();
  if (face) {
    const auto v = mesh.vertices(*face);
    for (int j = 0; j < 3; ++j) reach = std::max(reach, 2 * (mesh.position(v[j]) - mesh.position(v[(j + 1) % 3])).norm());
  }
  return reach;
}

//! The faces the points lie on (nothing for a point off the mesh): one face grid for all of them,
//! one per point only when some point is off the mesh.
std::vector<std::optional<Face>> faces_under(const SurfaceMesh& mesh, const std::vector<Vec3>& points) {
  std::vector<CornerPoint> all;
  for (const Vec3& p : points) all.push_back({p, "point"});
  std::vector<std::optional<Face>> faces;
  try {
    for (const SnappedCorner& s : snap_corners(mesh, all)) faces.push_back(s.face);
    return faces;
  } catch (const InvalidInputError&) {
    faces.clear();
  }
  for (const CornerPoint& p : all) try {
      faces.push_back(snap_corners(mesh, {p}).front().face);
    } catch (const InvalidInputError&) {
      faces.emplace_back();
    }
  return faces;
}

}  // namespace

std::vector<CornerId> user_corner_ids(const PatchLayout& layout) {
  const SurfaceMesh& m = layout.base();
  const std::vector<std::optional<Face>> faces = faces_under(m, layout.user_corners);
  std::vector<CornerId> ids;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    CornerId best;
    double best_d = user_corner_reach(m, faces[i]);
    for (std::size_t c = 0; c < layout.corners().size(); ++c) {
      if (!layout.corners()[c].alive) continue;
      if (const double d = (layout.corners()[c].point.position(m) - layout.user_corners[i]).norm(); d <= best_d) {
        best_d = d;
        best = CornerId(c);
      }
    }
    ids.push_back(best);
  }
  return ids;
}

UserCornerEdit add_user_corner(PatchLayout& layout, const Vec3& at, const SegmentLayoutOptions& options, SegmentedLayout* segmentation) {
  constexpr const char* op = "add_corner";
  const SurfaceMesh& mesh = layout.base();
  const detail::MeshTarget target = detail::snap_to_mesh(mesh, at, std::string(op) + ": the new corner");
  std::vector<CornerPoint> points;
  for (std::size_t i = 0; i < layout.user_corners.size(); ++i)
    points.push_back({layout.user_corners[i], "user corner " + std::to_string(i)});
  const std::vector<SnappedCorner> snapped = snap_corners(mesh, points);
  for (std::size_t i = 0; i < snapped.size(); ++i)
    if (snapped[i].face == target.face)
      throw InvalidInputError(std::string(op) + ": the new corner and user corner " + std::to_string(i) + " are both on face " +
                              std::to_string(target.face.value()) + " at " + detail::format_position(mesh.centroid(target.face)));
  UserCornerEdit result;
  std::string why;
  const bool local = edit_locally(
      layout, op,
      [&](PatchLayout& l, Routing routing, std::vector<CurveId>& curves) {
        const detail::MeshTarget t = &l.base() == &mesh ? target : detail::snap_to_mesh(l.base(), target.closest, op);
        result = add_locally(l, t, routing, curves);
        // The user corner is where its corner is (so user_corner_ids finds it exactly).
        l.user_corners.push_back(l.corner(result.corner).point.position(l.base()));
      },
      why);
  if (local) return result;
  result = UserCornerEdit{};
  result.why_whole = why;
  std::vector<Vec3> corners = layout.user_corners;
  corners.push_back(target.closest);
  segment_again(layout, std::move(corners), options, op, segmentation);
  result.whole = true;
  return result;
}

UserCornerEdit remove_user_corner(PatchLayout& layout, const Vec3& at, const SegmentLayoutOptions& options, SegmentedLayout* segmentation) {
  constexpr const char* op = "remove_corner";
  const SurfaceMesh& mesh = layout.base();
  std::vector<Vec3> corners = layout.user_corners;
  if (corners.empty()) throw InvalidInputError(std::string(op) + ": the layout has no user corners");
  std::size_t nearest = 0;
  for (std::size_t i = 1; i < corners.size(); ++i)
    if ((corners[i] - at).norm() < (corners[nearest] - at).norm()) nearest = i;
  const double tolerance = user_corner_reach(mesh, faces_under(mesh, {at}).front()), distance = (corners[nearest] - at).norm();
  if (distance > tolerance)
    throw InvalidInputError(std::string(op) + ": no user corner near " + detail::format_position(at) + ": the nearest, user corner " +
                            std::to_string(nearest) + " at " + detail::format_position(corners[nearest]) + ", is " +
                            std::to_string(distance) + " away (at most " + std::to_string(tolerance) +
                            ": 1% of the mesh's size, or two edges of the face there)");
  UserCornerEdit result;
  const CornerId c = user_corner_ids(layout)[nearest];
  std::string why;
  const bool local = edit_locally(
      layout, op,
      [&](PatchLayout& l, Routing routing, std::vector<CurveId>& curves) {
        if (!c.valid())
          throw TopologyError("user corner " + std::to_string(nearest) + " at " + detail::format_position(corners[nearest]) +
                              " is no longer a corner of the layout");
        result = remove_locally(l, c, routing, curves);
        l.user_corners.erase(l.user_corners.begin() + static_cast<std::ptrdiff_t>(nearest));
      },
      why);
  if (local) return result;
  result = UserCornerEdit{};
  result.why_whole = why;
  corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(nearest));
  segment_again(layout, std::move(corners), options, op, segmentation);
  result.whole = true;
  return result;
}

void resegment(PatchLayout& layout, const SegmentLayoutOptions& options) { segment_again(layout, layout.user_corners, options, "resegment", nullptr); }

}  // namespace meshfit
