#include "meshfit/layout/detail/edit_routing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <regex>

#include "meshfit/core/error.h"
#include "meshfit/layout/detail/curve_cut.h"
#include "meshfit/segmentation/corners.h"
#include "meshfit/layout/cut_mesh.h"
#include "meshfit/layout/plane_walk.h"

namespace meshfit::detail {
namespace {
// A plane whose normal is within about 11 degrees of the surface normal at an end does not cut the
// surface there in a curve (on a flat region it is the surface itself).
constexpr double max_tangency = 0.98;
}  // namespace

MeshTarget snap_to_mesh(const SurfaceMesh& mesh, const Vec3& p, const std::string& what) {
  const SnappedCorner s = snap_corners(mesh, {CornerPoint{p, what}}).front();
  return {s.closest, s.face, nearest_vertex_of_face(mesh, s.face, s.closest)};
}

std::vector<char> base_faces_of(const PatchLayout& layout, const CutLayout& cut, std::span<const PatchId> patches) {
  std::vector<char> in_set(layout.patches().size(), 0);
  for (const PatchId p : patches) in_set[p.index()] = 1;
  std::vector<char> allowed(layout.base().n_faces(), 0);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f)
    if (in_set[cut.face_patch[f].index()]) allowed[cut.face_origin[f].index()] = 1;
  return allowed;
}

std::optional<Vec3> closest_on_faces(const SurfaceMesh& mesh, const std::vector<char>& allowed, const Vec3& p) {
  std::optional<Vec3> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    if (!allowed[f]) continue;
    const auto v = mesh.vertices(Face(f));
    const Vec3 q = closest_point_on_triangle(p, mesh.position(v[0]), mesh.position(v[1]), mesh.position(v[2]));
    if (const double d = (q - p).squaredNorm(); d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return best;
}

Vec3 normal_at(const SurfaceMesh& mesh, const SurfacePoint& p) {
  Vec3 normal = Vec3::Zero();
  std::vector<Face> faces;
  faces_containing(mesh, p, faces);
  for (const Face f : faces) normal += mesh.face_area(f) * mesh.face_normal(f);
  return normal.norm() > 0 ? Vec3(normal.normalized()) : Vec3::Zero();
}

std::optional<Plane> normal_section(const SurfaceMesh& mesh, const SurfacePoint& a, const SurfacePoint& b) {
  const Vec3 normal = normal_at(mesh, a) + normal_at(mesh, b);
  const Vec3 pa = a.position(mesh), pb = b.position(mesh);
  if (!(normal.norm() > 0)) return std::nullopt;
  return plane_through(pa, pb, pa + normal.normalized() * (pb - pa).norm());
}

std::vector<SurfacePoint> route_on_planes(const SurfaceMesh& mesh, const SurfacePoint& a, const SurfacePoint& b,
                                          const std::vector<CandidatePlane>& planes, const std::vector<char>& allowed,
                                          const std::string& what) {
  std::string failures;
  for (const CandidatePlane& c : planes) {
    std::string why;
    if (!c.plane) {
      why = "its points are collinear";
    } else if (std::abs(c.plane->second.dot(normal_at(mesh, a))) > max_tangency ||
               std::abs(c.plane->second.dot(normal_at(mesh, b))) > max_tangency) {
      why = "it is (nearly) tangent to the surface";
    } else {
      PlaneWalkOptions o;
      o.allowed = [&](Face f) { return allowed[f.index()] != 0; };
      PlaneWalkResult r = walk_plane(mesh, a, b, c.plane->first, c.plane->second, o);
      if (r.ok()) return snap_path(mesh, r.points, CutOptions{}.snap_fraction);
      why = r.failure;
    }
    failures += (failures.empty() ? "" : "; ") + c.name + ": " + why;
  }
  throw TopologyError(what + ": no plane reaches " + point_text(mesh, b) + " from " + point_text(mesh, a) +
                      " inside the patches it may use (" + (failures.empty() ? "no plane" : failures) + ")");
}

Barriers barriers_of(const PatchLayout& layout, std::span<const CurveId> rerouted) {
  const SurfaceMesh& mesh = layout.base();
  Barriers b{std::vector<char>(mesh.n_vertices(), 0), std::vector<char>(mesh.n_edges(), 0)};
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) b.vertex[v] = mesh.is_boundary(Vertex(v)) ? 1 : 0;
  for (std::size_t k = 0; k < layout.curves().size(); ++k) {
    const Curve& curve = layout.curves()[k];
    if (!curve.alive || std::find(rerouted.begin(), rerouted.end(), CurveId(k)) != rerouted.end()) continue;
    for (const SurfacePoint& p : snap_path(mesh, curve.path, CutOptions{}.snap_fraction)) {
      if (p.is_vertex())
        b.vertex[p.vertex.index()] = 1;
      else
        b.edge[mesh.edge(p.halfedge).index()] = 1;
    }
  }
  return b;
}

std::vector<char> vertices_inside(const PatchLayout& layout, const CutLayout& cut, std::span<const PatchId> patches, const Barriers& barriers) {
  const std::size_t nv = layout.base().n_vertices();
  std::vector<char> in_set(layout.patches().size(), 0);
  for (const PatchId p : patches) in_set[p.index()] = 1;
  std::vector<char> seen(nv, 0), outside(nv, 0);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f)
    for (const Vertex v : cut.mesh.vertices(Face(f))) {
      if (v.index() >= nv) continue;  // a vertex the cut made on a base edge
      seen[v.index()] = 1;
      if (!in_set[cut.face_patch[f].index()]) outside[v.index()] = 1;
    }
  std::vector<char> inside(nv, 0);
  for (std::size_t v = 0; v < nv; ++v) inside[v] = seen[v] && !outside[v] && !barriers.vertex[v];
  return inside;
}

std::vector<SurfacePoint> shortest_inside(const SurfaceMesh& mesh, const SurfacePoint& a, const SurfacePoint& b, Barriers& barriers) {
  // The vertices a path may start from and end at: the end itself, or its edge's two ends.
  auto ends_of = [&](const SurfacePoint& p) {
    std::vector<Vertex> out;
    if (p.is_vertex()) {
      out.push_back(p.vertex);
    } else {
      for (const Vertex v : {mesh.from_vertex(p.halfedge), mesh.to_vertex(p.halfedge)})
        if (!barriers.vertex[v.index()]) out.push_back(v);
    }
    return out;
  };
  const std::vector<Vertex> sources = ends_of(a), goals = ends_of(b);
  const Vec3 pa = a.position(mesh), pb = b.position(mesh);
  std::vector<double> dist(mesh.n_vertices(), std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(mesh.n_vertices(), -1);
  std::vector<char> goal(mesh.n_vertices(), 0);
  for (const Vertex g : goals) goal[g.index()] = 1;
  using Item = std::pair<double, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (const Vertex s : sources) {
    const double d = (mesh.position(s) - pa).norm();
    if (d < dist[s.index()]) dist[s.index()] = d, queue.push({d, s.value()});
  }
  Vertex reached;
  double best = std::numeric_limits<double>::infinity();
  while (!queue.empty()) {
    // Plain copies, not a structured binding: the lambda below captures d (clang before 16 cannot
    // capture a binding).
    const double d = queue.top().first;
    const Vertex v(queue.top().second);
    queue.pop();
    if (d > dist[v.index()] || d >= best) continue;
    if (goal[v.index()]) {
      // An end inside an edge is one more step away.
      const double total = d + (pb - mesh.position(v)).norm();
      if (total < best) best = total, reached = v;
      continue;
    }
    // Only the ends may be barred: a barred start is left, a barred vertex is never entered.
    mesh.for_each_outgoing(v, [&](Halfedge h) {
      const Vertex w = mesh.to_vertex(h);
      if (barriers.edge[mesh.edge(h).index()] || (barriers.vertex[w.index()] && !goal[w.index()])) return;
      const double dw = d + (mesh.position(w) - mesh.position(v)).norm();
      if (dw < dist[w.index()]) {
        dist[w.index()] = dw;
        parent[w.index()] = v.value();
        queue.push({dw, w.value()});
      }
    });
  }
  if (!reached.valid()) return {};
  std::vector<SurfacePoint> path;
  if (!b.is_vertex()) path.push_back(b);
  for (Vertex v = reached; v.valid(); v = parent[v.index()] >= 0 ? Vertex(parent[v.index()]) : Vertex()) path.push_back(SurfacePoint::at_vertex(v));
  if (!a.is_vertex()) path.push_back(a);
  std::reverse(path.begin(), path.end());
  for (std::size_t i = 1; i + 1 < path.size(); ++i)
    if (path[i].is_vertex()) barriers.vertex[path[i].vertex.index()] = 1;
  return path;
}

void bar_points(const SurfaceMesh& mesh, std::span<const SurfacePoint> points, Barriers& barriers) {
  for (const SurfacePoint& p : points) {
    if (p.is_vertex())
      barriers.vertex[p.vertex.index()] = 1;
    else
      barriers.edge[mesh.edge(p.halfedge).index()] = 1;
  }
}

std::optional<Joint> joining_point(const SurfaceMesh& mesh, const std::vector<SurfacePoint>& old, const std::vector<char>& inside,
                                   const Barriers& barriers) {
  auto free = [&](Vertex v) { return inside[v.index()] && !barriers.vertex[v.index()]; };
  for (std::size_t i = old.size() - 1; i-- > 0;) {
    const SurfacePoint& p = old[i];
    if (p.is_vertex()) {
      if (free(p.vertex)) return Joint{i, p.vertex};
      continue;
    }
    Vertex best;
    double best_d = std::numeric_limits<double>::infinity();
    for (const Halfedge h : {p.halfedge, mesh.opposite(p.halfedge)}) {
      if (!h.valid()) continue;
      for (const Vertex v : mesh.vertices(mesh.face(h)))
        if (free(v))
          if (const double d = (mesh.position(v) - p.position(mesh)).squaredNorm(); d < best_d) best_d = d, best = v;
    }
    if (best.valid()) return Joint{i, best};
  }
  return std::nullopt;
}

std::string user_reason(const SurfaceMesh& mesh, const std::string& internal) { return user_refusal(mesh, internal).text; }

UserReason user_refusal(const SurfaceMesh& mesh, const std::string& internal) {
  auto has = [&](const char* part) { return internal.find(part) != std::string::npos; };
  // The place: the face the cut names, or the first position the message gives.
  std::optional<Vec3> where;
  std::smatch m;
  static const std::regex face_re("inside face ([0-9]+)"),
      position_re("\\(([-+0-9.eE]+), ([-+0-9.eE]+), ([-+0-9.eE]+)\\)");
  if (std::regex_search(internal, m, face_re)) {
    const std::size_t f = std::stoul(m[1].str());
    if (f < mesh.n_faces()) {
      const auto v = mesh.vertices(Face(f));
      where = (mesh.position(v[0]) + mesh.position(v[1]) + mesh.position(v[2])) / 3;
    }
  } else if (std::regex_search(internal, m, position_re)) {
    where = Vec3(std::stod(m[1].str()), std::stod(m[2].str()), std::stod(m[3].str()));
  }
  const std::string place = where ? format_position(*where) : "";
  const std::string at = place.empty() ? "" : " at " + place;
  const auto said = [&](std::string text) { return UserReason{std::move(text), where}; };
  if (has("cross") || has(" meet at ") || has(" share ") || has("twice") || has("passes through corner")) return said("two curves would cross" + at);
  if (has("outside the patches beside")) return said("the curve cannot leave its two patches" + (place.empty() ? "" : " (" + place + " is outside them)"));
  if (has("before the point")) return said("the curve would reach its end before the point" + at);
  if (has("outside the patches")) return said("the corner cannot leave its patches here" + (place.empty() ? "" : " (" + place + " is outside them)"));
  if (has("onto the mesh boundary")) return said("a corner inside the mesh cannot move onto the mesh boundary" + at);
  if (std::regex_search(internal, m, std::regex("is where corner ([0-9]+) is"))) return said("corner " + m[1].str() + " is there" + at);
  if (has("no plane reaches") || has("no path inside"))
    return said("its curves cannot be drawn inside its patches" + (place.empty() ? "" : " (none reaches " + place + ")"));
  if (has("sides") || has("disk") || has("enclose")) return said("a patch next to it would fold over");
  // Already the user's terms: the reason after the operation's name.
  const std::size_t colon = internal.find(": ");
  return said(colon == std::string::npos ? internal : internal.substr(colon + 2));
}

void append_path(const SurfaceMesh& mesh, std::vector<SurfacePoint>& path, const std::vector<SurfacePoint>& more) {
  for (const SurfacePoint& p : more)
    if (path.empty() || !same_point(mesh, path.back(), p)) path.push_back(p);
}

std::string point_text(const SurfaceMesh& mesh, const SurfacePoint& p) { return format_position(p.position(mesh)); }

}  // namespace meshfit::detail
