#include "meshfit/layout/refine_layout.h"

#include <algorithm>
#include <limits>
#include <memory>

#include "meshfit/core/assert.h"
#include "meshfit/mesh/refine.h"
#include "meshfit/layout/cut_mesh.h"

namespace meshfit {
namespace {

//! The edges a point lies on: all edges at a vertex, its own edge for an edge point.
std::vector<Edge> edges_at(const SurfaceMesh& m, const SurfacePoint& p) {
  std::vector<Edge> edges;
  if (!p.is_vertex()) {
    edges.push_back(m.edge(p.halfedge));
    return edges;
  }
  m.for_each_outgoing(p.vertex, [&](Halfedge h) {
    edges.push_back(m.edge(h));
    edges.push_back(m.edge(m.prev(h)));  // the last edge of a boundary vertex's fan
  });
  return edges;
}

//! The vertex that refine_faces put on the split edge (a, b): the common neighbour of a and b added
//! by the refinement (index >= n_old) nearest the edge's middle; invalid when the edge was not split.
Vertex midpoint_vertex(const SurfaceMesh& m, Vertex a, Vertex b, std::size_t n_old) {
  bool adjacent = false;
  std::vector<Vertex> around_a;
  m.for_each_outgoing(a, [&](Halfedge h) {
    around_a.push_back(m.to_vertex(h));
    around_a.push_back(m.from_vertex(m.prev(h)));
    adjacent = adjacent || m.to_vertex(h) == b || m.from_vertex(m.prev(h)) == b;
  });
  if (adjacent) return Vertex();
  const Vec3 middle = 0.5 * (m.position(a) + m.position(b));
  Vertex best;
  double best_d = std::numeric_limits<double>::infinity();
  m.for_each_outgoing(b, [&](Halfedge h) {
    for (const Vertex w : {m.to_vertex(h), m.from_vertex(m.prev(h))}) {
      if (w.index() < n_old || std::find(around_a.begin(), around_a.end(), w) == around_a.end()) continue;
      const double d = (m.position(w) - middle).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = w;
      }
    }
  });
  MESHFIT_ENSURE(best.valid(), "refine_layout_mesh: edge " << a.value() << "-" << b.value() << " is neither kept nor split");
  return best;
}

}  // namespace

std::vector<CurveId> curves_crossing_single_face(const PatchLayout& layout) {
  const SurfaceMesh& m = layout.base();
  std::vector<CurveId> result;
  for (std::size_t k = 0; k < layout.curves().size(); ++k) {
    const Curve& c = layout.curves()[k];
    if (!c.alive) continue;
    std::vector<SurfacePoint> path = snap_path(m, c.path, CutOptions{}.snap_fraction);
    if (path.size() != 2) continue;
    const std::vector<Edge> a = edges_at(m, path[0]), b = edges_at(m, path[1]);
    const bool common = std::any_of(a.begin(), a.end(), [&](Edge e) { return std::find(b.begin(), b.end(), e) != b.end(); });
    if (!common) result.push_back(CurveId(k));
  }
  return result;
}

PatchLayout refine_layout_mesh(const PatchLayout& layout, std::span<const CurveId> curves, int rings) {
  const CutLayout cut = layout.cut();
  const SurfaceMesh& coarse = cut.mesh;
  std::vector<Vertex> around;
  for (const CurveId k : curves)
    for (const Vertex v : cut.curve_vertices[k.index()]) around.push_back(v);
  const std::vector<char> marked = mark_faces_near(coarse, {}, around, rings);
  RefineResult refined = refine_faces(coarse, marked);
  auto fine = std::make_shared<const SurfaceMesh>(std::move(refined.mesh));

  // The connectivity carries over as it is; only the points move onto the finer mesh.
  LayoutTables tables = layout.tables();
  for (LayoutCorner& c : tables.corners)
    if (!c.alive) c.point = SurfacePoint::at_vertex(Vertex(0));
  for (std::size_t k = 0; k < tables.curves.size(); ++k) {
    Curve& c = tables.curves[k];
    c.path.clear();
    if (!c.alive) continue;
    const std::vector<Vertex>& chain = cut.curve_vertices[k];
    MESHFIT_ENSURE(chain.size() >= 2, "refine_layout_mesh: curve " << k << " has no edge in the cut mesh");
    c.path.push_back(SurfacePoint::at_vertex(chain.front()));
    for (std::size_t i = 1; i < chain.size(); ++i) {
      if (const Vertex mid = midpoint_vertex(*fine, chain[i - 1], chain[i], coarse.n_vertices()); mid.valid())
        c.path.push_back(SurfacePoint::at_vertex(mid));
      c.path.push_back(SurfacePoint::at_vertex(chain[i]));
    }
    tables.corners[c.start.index()].point = SurfacePoint::at_vertex(chain.front());
    tables.corners[c.end.index()].point = SurfacePoint::at_vertex(chain.back());
  }
  PatchLayout result = PatchLayout::adopt(fine, std::move(tables));
  result.user_corners = layout.user_corners;
  return result;
}

}  // namespace meshfit
