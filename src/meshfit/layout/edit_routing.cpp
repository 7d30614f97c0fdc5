#include "meshfit/layout/detail/edit_routing.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

void append_path(const SurfaceMesh& mesh, std::vector<SurfacePoint>& path, const std::vector<SurfacePoint>& more) {
  for (const SurfacePoint& p : more)
    if (path.empty() || !same_point(mesh, path.back(), p)) path.push_back(p);
}

std::string point_text(const SurfaceMesh& mesh, const SurfacePoint& p) { return format_position(p.position(mesh)); }

}  // namespace meshfit::detail
