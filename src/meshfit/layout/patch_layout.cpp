#include "meshfit/layout/patch_layout.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"
#include "meshfit/layout/detail/curve_cut.h"

namespace meshfit {
namespace detail {

Halfedge find_halfedge(const SurfaceMesh& mesh, Vertex u, Vertex v) {
  Halfedge found;
  mesh.for_each_outgoing(u, [&](Halfedge h) {
    if (mesh.to_vertex(h) == v) found = h;
  });
  return found;
}

std::string point_problem(const SurfaceMesh& base, const SurfacePoint& p) {
  if (p.is_vertex()) {
    if (p.vertex.index() >= base.n_vertices())
      return "is vertex " + std::to_string(p.vertex.value()) + " of a mesh with " + std::to_string(base.n_vertices()) + " vertices";
    return {};
  }
  if (!p.halfedge.valid() || p.halfedge.index() >= base.n_halfedges()) return "is neither a vertex nor on a halfedge of the mesh";
  if (!(p.t > 0 && p.t < 1)) return "has edge parameter t = " + std::to_string(p.t) + " outside (0, 1)";
  return {};
}

std::string path_problem(const SurfaceMesh& base, const std::vector<SurfacePoint>& path) {
  for (std::size_t i = 0; i < path.size(); ++i)
    if (const std::string why = point_problem(base, path[i]); !why.empty()) return "point " + std::to_string(i) + " " + why;
  return {};
}

CutResult cut_along_curves(const PatchLayout& layout) {
  MESHFIT_ENSURE(layout.base_ptr() != nullptr, "PatchLayout without a base mesh");
  const SurfaceMesh& base = layout.base();
  std::vector<std::vector<SurfacePoint>> paths(layout.curves().size());
  for (std::size_t k = 0; k < layout.curves().size(); ++k) {
    const Curve& c = layout.curves()[k];
    if (!c.alive) continue;
    if (const std::string why = path_problem(base, c.path); !why.empty())
      throw TopologyError("layout: curve " + std::to_string(k) + ": " + why);
    paths[k] = c.path;
  }
  try {
    return cut_mesh(base, paths);
  } catch (const InvalidInputError& e) {
    throw TopologyError(std::string("layout: cannot cut the mesh along the curves: ") + e.what());
  }
}

std::string format_position(const Vec3& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

}  // namespace detail

PatchLayout PatchLayout::adopt(std::shared_ptr<const SurfaceMesh> base, LayoutTables tables) {
  PatchLayout l(std::move(base));
  l.tables_ = std::move(tables);
  return l;
}

Curve& PatchLayout::live_curve(CurveId k, const char* operation) {
  MESHFIT_ENSURE(k.valid() && k.index() < tables_.curves.size() && tables_.curves[k.index()].alive,
                 operation << ": curve " << k.value() << " is not a live curve of the " << tables_.curves.size());
  return tables_.curves[k.index()];
}

Patch& PatchLayout::live_patch(PatchId p, const char* operation) {
  MESHFIT_ENSURE(p.valid() && p.index() < tables_.patches.size() && tables_.patches[p.index()].alive,
                 operation << ": patch " << p.value() << " is not a live patch of the " << tables_.patches.size());
  return tables_.patches[p.index()];
}

LayoutCorner& PatchLayout::live_corner(CornerId c, const char* operation) {
  MESHFIT_ENSURE(c.valid() && c.index() < tables_.corners.size() && tables_.corners[c.index()].alive,
                 operation << ": corner " << c.value() << " is not a live corner of the " << tables_.corners.size());
  return tables_.corners[c.index()];
}

CornerId PatchLayout::add_corner(const SurfacePoint& p) {
  tables_.corners.push_back({base_ ? canonical_point(*base_, p) : p, true});
  return CornerId(tables_.corners.size() - 1);
}

void PatchLayout::move_corner(CornerId c, const SurfacePoint& p) {
  live_corner(c, "move_corner").point = base_ ? canonical_point(*base_, p) : p;
}

void PatchLayout::remove_corner(CornerId c) {
  LayoutCorner& corner = live_corner(c, "remove_corner");
  for (std::size_t k = 0; k < tables_.curves.size(); ++k) {
    const Curve& curve = tables_.curves[k];
    MESHFIT_ENSURE(!curve.alive || (curve.start != c && curve.end != c),
                   "remove_corner: corner " << c.value() << " is an end of live curve " << k);
  }
  corner.alive = false;
}

CurveId PatchLayout::add_curve(CornerId start, CornerId end, std::vector<SurfacePoint> path) {
  live_corner(start, "add_curve");
  live_corner(end, "add_curve");
  Curve c;
  c.start = start;
  c.end = end;
  c.path = std::move(path);
  tables_.curves.push_back(std::move(c));
  return CurveId(tables_.curves.size() - 1);
}

void PatchLayout::set_path(CurveId k, std::vector<SurfacePoint> path) { live_curve(k, "set_path").path = std::move(path); }

CurveSplit PatchLayout::split_curve(CurveId k, std::size_t index) {
  const Curve old = live_curve(k, "split_curve");
  MESHFIT_ENSURE(index > 0 && index + 1 < old.path.size(), "split_curve: point " << index << " is not inside curve " << k.value());
  const CornerId m = add_corner(old.path[index]);
  const SurfacePoint mp = corner(m).point;
  std::vector<SurfacePoint> first(old.path.begin(), old.path.begin() + static_cast<std::ptrdiff_t>(index) + 1);
  std::vector<SurfacePoint> rest(old.path.begin() + static_cast<std::ptrdiff_t>(index), old.path.end());
  first.back() = rest.front() = mp;
  Curve& kept = tables_.curves[k.index()];
  kept.path = std::move(first);
  kept.end = m;
  const CurveId k2 = add_curve(m, old.end, std::move(rest));
  for (PatchId p : {old.left, old.right}) {
    if (!p.valid()) continue;
    std::vector<PatchSide> sides = patch(p).sides;
    const auto it = std::find_if(sides.begin(), sides.end(), [&](const PatchSide& s) { return s.curve == k; });
    if (it == sides.end()) continue;
    const bool forward = it->forward;
    const auto at = sides.erase(it);
    if (forward) sides.insert(at, {{k, true}, {k2, true}});
    else sides.insert(at, {{k2, false}, {k, false}});
    set_sides(p, std::move(sides));
  }
  return {m, k2};
}

void PatchLayout::remove_curve(CurveId k) {
  Curve& c = live_curve(k, "remove_curve");
  for (std::size_t p = 0; p < tables_.patches.size(); ++p) {
    const Patch& patch = tables_.patches[p];
    MESHFIT_ENSURE(!patch.alive || std::none_of(patch.sides.begin(), patch.sides.end(), [&](const PatchSide& s) { return s.curve == k; }),
                   "remove_curve: curve " << k.value() << " is a side of live patch " << p);
  }
  c.alive = false;
}

void PatchLayout::check_sides(PatchId p, const std::vector<PatchSide>& sides, const char* operation) const {
  MESHFIT_ENSURE(!sides.empty(), operation << ": a patch needs sides");
  for (std::size_t i = 0; i < sides.size(); ++i) {
    const PatchSide& s = sides[i];
    MESHFIT_ENSURE(s.curve.valid() && s.curve.index() < tables_.curves.size() && tables_.curves[s.curve.index()].alive,
                   operation << ": side " << i << " names curve " << s.curve.value() << ", not a live curve of the " << tables_.curves.size());
    const PatchId owner = s.forward ? curve(s.curve).left : curve(s.curve).right;
    MESHFIT_ENSURE(!owner.valid() || owner == p || owner.index() >= tables_.patches.size() || !patch(owner).alive,
                   operation << ": the " << (s.forward ? "left" : "right") << " of curve " << s.curve.value() << " is patch "
                             << owner.value() << "'s already");
  }
  for (std::size_t i = 0; i < sides.size(); ++i)
    MESHFIT_ENSURE(side_end(sides[i]) == side_start(sides[(i + 1) % sides.size()]),
                   operation << ": side " << i << " (curve " << sides[i].curve.value() << ") ends at corner " << side_end(sides[i]).value()
                             << ", the next side starts at corner " << side_start(sides[(i + 1) % sides.size()]).value());
}

void PatchLayout::attach(PatchId p) {
  const std::vector<PatchSide>& sides = tables_.patches[p.index()].sides;
  const std::size_t n = sides.size();
  for (std::size_t i = 0; i < n; ++i) {
    Curve& c = tables_.curves[sides[i].curve.index()];
    const CurveId prev = sides[(i + n - 1) % n].curve, next = sides[(i + 1) % n].curve;
    if (sides[i].forward) {
      c.left = p;
      c.left_prev = prev;
      c.left_next = next;
    } else {
      c.right = p;
      c.right_prev = prev;
      c.right_next = next;
    }
  }
}

void PatchLayout::detach(PatchId p) {
  for (const PatchSide& s : tables_.patches[p.index()].sides) {
    if (!s.curve.valid() || s.curve.index() >= tables_.curves.size()) continue;
    Curve& c = tables_.curves[s.curve.index()];
    if (s.forward && c.left == p) {
      c.left = PatchId();
      c.left_prev = c.left_next = CurveId();
    } else if (!s.forward && c.right == p) {
      c.right = PatchId();
      c.right_prev = c.right_next = CurveId();
    }
  }
}

PatchId PatchLayout::add_patch(std::vector<PatchSide> sides) {
  const PatchId p(tables_.patches.size());
  check_sides(p, sides, "add_patch");
  tables_.patches.push_back({std::move(sides), true});
  attach(p);
  return p;
}

void PatchLayout::set_sides(PatchId p, std::vector<PatchSide> sides) {
  live_patch(p, "set_sides");
  check_sides(p, sides, "set_sides");
  detach(p);
  tables_.patches[p.index()].sides = std::move(sides);
  attach(p);
}

void PatchLayout::remove_patch(PatchId p) {
  live_patch(p, "remove_patch");
  detach(p);
  tables_.patches[p.index()].alive = false;
  tables_.patches[p.index()].sides.clear();
}

void PatchLayout::update_wings() {
  std::vector<Curve>& curves = tables_.curves;
  for (Curve& c : curves) c.left_prev = c.left_next = c.right_prev = c.right_next = CurveId();
  for (const Patch& p : tables_.patches) {
    if (!p.alive) continue;
    const std::size_t n = p.sides.size();
    for (std::size_t i = 0; i < n; ++i) {
      const PatchSide& s = p.sides[i];
      if (!s.curve.valid() || s.curve.index() >= curves.size()) continue;
      Curve& c = curves[s.curve.index()];
      const CurveId prev = p.sides[(i + n - 1) % n].curve, next = p.sides[(i + 1) % n].curve;
      if (s.forward) {
        c.left_prev = prev;
        c.left_next = next;
      } else {
        c.right_prev = prev;
        c.right_next = next;
      }
    }
  }
}

std::size_t PatchLayout::n_alive_patches() const {
  return static_cast<std::size_t>(std::count_if(patches().begin(), patches().end(), [](const Patch& p) { return p.alive; }));
}
std::size_t PatchLayout::n_alive_curves() const {
  return static_cast<std::size_t>(std::count_if(curves().begin(), curves().end(), [](const Curve& c) { return c.alive; }));
}
std::size_t PatchLayout::n_alive_corners() const {
  return static_cast<std::size_t>(std::count_if(corners().begin(), corners().end(), [](const LayoutCorner& c) { return c.alive; }));
}

Vec3 CutLayout::patch_centroid(PatchId p) const {
  Vec3 sum = Vec3::Zero();
  double area = 0;
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    if (face_patch[f] != p) continue;
    const double a = mesh.face_area(Face(f));
    sum += a * mesh.centroid(Face(f));
    area += a;
  }
  return area > 0 ? Vec3(sum / area) : Vec3::Zero();
}

CutLayout PatchLayout::cut() const {
  CutResult r = detail::cut_along_curves(*this);
  CutLayout out;
  out.mesh = std::move(r.mesh);
  out.face_origin = std::move(r.face_origin);
  out.curve_vertices = std::move(r.curves);
  const SurfaceMesh& m = out.mesh;
  const std::size_t n_faces = m.n_faces();
  auto usable = [&](PatchId p) { return p.valid() && p.index() < patches().size() && patches()[p.index()].alive; };

  // 1. Curve edges, and the faces on either side of each curve seeded with its patches.
  std::vector<char> curve_edge(m.n_edges(), 0);
  std::vector<PatchId> patch_of(n_faces);
  std::vector<std::int32_t> seeded_by(n_faces, -1);  // the curve that seeded the face
  std::vector<std::int32_t> queue;
  queue.reserve(n_faces);
  auto seed = [&](Face f, PatchId p, std::size_t k, const char* side) {
    if (!usable(p)) return;
    PatchId& have = patch_of[f.index()];
    if (!have.valid()) {
      have = p;
      seeded_by[f.index()] = static_cast<std::int32_t>(k);
      queue.push_back(f.value());
    } else if (have != p) {
      throw TopologyError("layout: face " + std::to_string(f.value()) + " of the cut mesh at " +
                          detail::format_position(m.centroid(f)) + " is in patch " + std::to_string(have.value()) +
                          " (beside curve " + std::to_string(seeded_by[f.index()]) + ") and in patch " +
                          std::to_string(p.value()) + " (on the " + side + " of curve " + std::to_string(k) + ")");
    }
  };
  for (std::size_t k = 0; k < curves().size(); ++k) {
    const Curve& c = curves()[k];
    if (!c.alive) continue;
    const auto& chain = out.curve_vertices[k];
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const Halfedge uv = detail::find_halfedge(m, chain[i], chain[i + 1]);
      const Halfedge vu = detail::find_halfedge(m, chain[i + 1], chain[i]);
      if (!uv.valid() && !vu.valid())
        throw TopologyError("layout: curve " + std::to_string(k) + " is crossed by another curve between " +
                            detail::format_position(m.position(chain[i])) + " and " +
                            detail::format_position(m.position(chain[i + 1])) + " (its cut-mesh vertices " +
                            std::to_string(chain[i].value()) + " and " + std::to_string(chain[i + 1].value()) +
                            " are not joined by an edge)");
      curve_edge[m.edge(uv.valid() ? uv : vu).index()] = 1;
      if (uv.valid()) seed(m.face(uv), c.left, k, "left");
      if (vu.valid()) seed(m.face(vu), c.right, k, "right");
    }
  }

  // 2. Flood fill across edges that are not on a curve.
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Face f(queue[head]);
    const PatchId p = patch_of[f.index()];
    for (int i = 0; i < 3; ++i) {
      const Halfedge h = m.halfedge(f, i);
      if (m.is_boundary(h) || curve_edge[m.edge(h).index()]) continue;
      const Face g = m.face(m.opposite(h));
      PatchId& q = patch_of[g.index()];
      if (!q.valid()) {
        q = p;
        queue.push_back(g.value());
      } else if (q != p) {
        throw TopologyError("layout: patches " + std::to_string(p.value()) + " and " + std::to_string(q.value()) +
                            " meet across an edge that is on no curve, at " +
                            detail::format_position(0.5 * (m.position(m.from_vertex(h)) + m.position(m.to_vertex(h)))) +
                            " (cut-mesh faces " + std::to_string(f.value()) + " and " + std::to_string(g.value()) +
                            "): the curves do not separate them");
      }
    }
  }

  // 3. Every face reached.
  if (queue.size() != n_faces) {
    std::size_t first = 0;
    while (patch_of[first].valid()) ++first;
    throw TopologyError("layout: " + std::to_string(n_faces - queue.size()) + " of " + std::to_string(n_faces) +
                        " cut-mesh faces are in no patch, the first is face " + std::to_string(first) + " at " +
                        detail::format_position(m.centroid(Face(first))) + " (in base face " +
                        std::to_string(out.face_origin[first].value()) + ")");
  }
  out.face_patch = std::move(patch_of);
  return out;
}

}  // namespace meshfit
