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
  std::vector<std::vector<SurfacePoint>> paths(layout.curves.size());
  for (std::size_t k = 0; k < layout.curves.size(); ++k) {
    const Curve& c = layout.curves[k];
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

CornerId PatchLayout::add_corner(const SurfacePoint& p) {
  corners.push_back({base_ ? canonical_point(*base_, p) : p, true});
  return CornerId(corners.size() - 1);
}

CurveId PatchLayout::add_curve(CornerId start, CornerId end, std::vector<SurfacePoint> path) {
  Curve c;
  c.start = start;
  c.end = end;
  c.path = std::move(path);
  curves.push_back(std::move(c));
  return CurveId(curves.size() - 1);
}

PatchId PatchLayout::add_patch(std::vector<PatchSide> sides) {
  const PatchId p(patches.size());
  for (const PatchSide& s : sides) {
    MESHFIT_ENSURE(s.curve.valid() && s.curve.index() < curves.size(), "add_patch: side names curve " << s.curve.value()
                                                                          << " of " << curves.size());
    Curve& c = curves[s.curve.index()];
    (s.forward ? c.left : c.right) = p;
  }
  patches.push_back({std::move(sides), true});
  return p;
}

void PatchLayout::update_wings() {
  for (Curve& c : curves) c.left_prev = c.left_next = c.right_prev = c.right_next = CurveId();
  for (const Patch& p : patches) {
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
  return static_cast<std::size_t>(std::count_if(patches.begin(), patches.end(), [](const Patch& p) { return p.alive; }));
}
std::size_t PatchLayout::n_alive_curves() const {
  return static_cast<std::size_t>(std::count_if(curves.begin(), curves.end(), [](const Curve& c) { return c.alive; }));
}
std::size_t PatchLayout::n_alive_corners() const {
  return static_cast<std::size_t>(std::count_if(corners.begin(), corners.end(), [](const LayoutCorner& c) { return c.alive; }));
}

CutLayout PatchLayout::cut() const {
  CutResult r = detail::cut_along_curves(*this);
  CutLayout out;
  out.mesh = std::move(r.mesh);
  out.face_origin = std::move(r.face_origin);
  out.curve_vertices = std::move(r.curves);
  const SurfaceMesh& m = out.mesh;
  const std::size_t n_faces = m.n_faces();
  auto usable = [&](PatchId p) { return p.valid() && p.index() < patches.size() && patches[p.index()].alive; };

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
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const Curve& c = curves[k];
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
