#include "meshfit/mesh/triangulate_polygon.h"

#include <cmath>

namespace meshfit {
namespace {

double cross2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Inside or on the boundary, with orientations within `eps` of zero counted as on it (points
// computed as edge midpoints are collinear with the edge only up to rounding).
bool inside_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c, double eps) {
  return cross2(a, b, p) >= -eps && cross2(b, c, p) >= -eps && cross2(c, a, p) >= -eps;
}

}  // namespace

void triangulate_polygon(std::span<const Vec3> positions, std::span<const std::int64_t> polygon,
                         std::vector<std::array<std::int32_t, 3>>& out) {
  const std::size_t n = polygon.size();
  auto idx = [&](std::size_t i) { return static_cast<std::int32_t>(polygon[i]); };
  auto fan = [&] {
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({idx(0), idx(i), idx(i + 1)});
  };
  if (n == 3) {
    fan();
    return;
  }
  // Newell normal and a 2D frame of its plane.
  Vec3 normal = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = positions[static_cast<std::size_t>(polygon[i])];
    const Vec3& b = positions[static_cast<std::size_t>(polygon[(i + 1) % n])];
    normal += Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()), (a.x() - b.x()) * (a.y() + b.y()));
  }
  const double len = normal.norm();
  if (!(len > 0)) {
    fan();
    return;
  }
  normal /= len;
  const Vec3 helper = std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = normal.cross(helper).normalized();
  const Vec3 e2 = normal.cross(e1);
  std::vector<Vec2> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& q = positions[static_cast<std::size_t>(polygon[i])];
    p[i] = Vec2(q.dot(e1), q.dot(e2));
  }
  Vec2 lo = p[0], hi = p[0];
  for (const Vec2& q : p) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const double eps = 1e-12 * (hi - lo).squaredNorm();
  // Ear clipping over a ring of remaining corners (counter-clockwise in this frame). An ear must
  // have a clearly positive area, so collinear corners (points inside an edge) are never clipped
  // as degenerate triangles.
  std::vector<std::size_t> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = i;
  const std::size_t start_size = out.size();
  while (ring.size() > 3) {
    bool clipped = false;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const std::size_t a = ring[(k + ring.size() - 1) % ring.size()], b = ring[k], c = ring[(k + 1) % ring.size()];
      if (cross2(p[a], p[b], p[c]) <= eps) continue;
      bool empty = true;
      for (std::size_t j : ring)
        if (j != a && j != b && j != c && inside_triangle(p[j], p[a], p[b], p[c], eps)) {
          empty = false;
          break;
        }
      if (!empty) continue;
      out.push_back({idx(a), idx(b), idx(c)});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
      break;
    }
    if (!clipped) {
      // Self-intersecting or degenerate outline: give up on ears and fan the whole polygon.
      out.resize(start_size);
      fan();
      return;
    }
  }
  out.push_back({idx(ring[0]), idx(ring[1]), idx(ring[2])});
}

}  // namespace meshfit
