#include "meshfit/mesh/closest_face.h"

#include <algorithm>
#include <cmath>

namespace meshfit {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the vertices, edges and face (Ericson, Real-Time Collision Detection §5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(denom > 0)) return a;  // degenerate triangle
  return a + ab * (vb / denom) + ac * (vc / denom);
}

FaceGrid::FaceGrid(const SurfaceMesh& mesh) : mesh_(mesh) {
  lo_ = hi_ = mesh.position(Vertex(0));
  double edge_sum = 0;
  for (const Vec3& p : mesh.positions()) {
    lo_ = lo_.cwiseMin(p);
    hi_ = hi_.cwiseMax(p);
  }
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const auto v = mesh.vertices(Face(f));
    edge_sum += (mesh.position(v[0]) - mesh.position(v[1])).norm();
  }
  const double nf = static_cast<double>(mesh.n_faces());
  const Vec3 ext = hi_ - lo_;
  // Cells about one edge long, but no more than about two cells per face in all.
  h_ = std::max(edge_sum / nf, std::cbrt(ext.x() * ext.y() * ext.z() / (2 * nf)));
  if (!(h_ > 0)) h_ = std::max(ext.maxCoeff(), 1.0);
  for (int a = 0; a < 3; ++a) n_[a] = std::clamp(static_cast<long>(std::floor(ext[a] / h_)) + 1, 1L, 1L << 20);
  while (static_cast<double>(n_[0]) * static_cast<double>(n_[1]) * static_cast<double>(n_[2]) > 4 * nf + 64) {
    h_ *= 1.25;
    for (int a = 0; a < 3; ++a) n_[a] = std::clamp(static_cast<long>(std::floor(ext[a] / h_)) + 1, 1L, 1L << 20);
  }
  const auto n_cells = static_cast<std::size_t>(n_[0] * n_[1] * n_[2]);
  offsets_.assign(n_cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < n_cells; ++c) offsets_[c + 1] += offsets_[c];
      faces_.resize(offsets_.back());
      fill.assign(offsets_.begin(), offsets_.end() - 1);
    }
    for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
      const auto v = mesh.vertices(Face(f));
      Vec3 flo = mesh.position(v[0]), fhi = flo;
      for (int i = 1; i < 3; ++i) {
        flo = flo.cwiseMin(mesh.position(v[i]));
        fhi = fhi.cwiseMax(mesh.position(v[i]));
      }
      const auto a = cell(flo), b = cell(fhi);
      for (long x = a[0]; x <= b[0]; ++x)
        for (long y = a[1]; y <= b[1]; ++y)
          for (long z = a[2]; z <= b[2]; ++z) {
            const std::size_t c = index(x, y, z);
            if (pass == 0) ++offsets_[c + 1];
            else faces_[fill[c]++] = static_cast<std::int32_t>(f);
          }
    }
  }
}

ClosestFace FaceGrid::closest(const Vec3& p, double limit) const {
  ClosestFace best{Face(), Vec3::Zero(), std::numeric_limits<double>::infinity()};
  const auto c0 = cell(p);
  for (long r = 0;; ++r) {
    const std::array<long, 3> lo{c0[0] - r, c0[1] - r, c0[2] - r}, hi{c0[0] + r, c0[1] + r, c0[2] + r};
    for (long x = std::max(lo[0], 0L); x <= std::min(hi[0], n_[0] - 1); ++x)
      for (long y = std::max(lo[1], 0L); y <= std::min(hi[1], n_[1] - 1); ++y) {
        const bool shell_xy = x == lo[0] || x == hi[0] || y == lo[1] || y == hi[1];
        for (long z = std::max(lo[2], 0L); z <= std::min(hi[2], n_[2] - 1); ++z) {
          if (!shell_xy && z != lo[2] && z != hi[2]) {
            z = hi[2] - 1;  // skip the inside, already searched
            continue;
          }
          const std::size_t c = index(x, y, z);
          for (std::uint32_t k = offsets_[c]; k < offsets_[c + 1]; ++k) test(p, faces_[k], best);
        }
      }
    // Anything not yet searched lies in cells outside the box of rings 0..r.
    double bound = std::numeric_limits<double>::infinity();
    bool all = true;
    for (int a = 0; a < 3; ++a) {
      if (lo[a] > 0) {
        all = false;
        bound = std::min(bound, std::max(0.0, p[a] - (lo_[a] + static_cast<double>(lo[a]) * h_)));
      }
      if (hi[a] < n_[a] - 1) {
        all = false;
        bound = std::min(bound, std::max(0.0, (lo_[a] + static_cast<double>(hi[a] + 1) * h_) - p[a]));
      }
    }
    if (all || best.distance <= bound) return best;
    if (bound > limit) return best.distance <= limit ? best : ClosestFace{Face(), Vec3::Zero(), best.distance};
  }
}

ClosestFace FaceGrid::brute_force(const Vec3& p) const {
  ClosestFace best{Face(), Vec3::Zero(), std::numeric_limits<double>::infinity()};
  for (std::size_t f = 0; f < mesh_.n_faces(); ++f) test(p, static_cast<std::int32_t>(f), best);
  return best;
}

void FaceGrid::test(const Vec3& p, std::int32_t f, ClosestFace& best) const {
  const auto v = mesh_.vertices(Face(f));
  const Vec3 q = closest_point_on_triangle(p, mesh_.position(v[0]), mesh_.position(v[1]), mesh_.position(v[2]));
  const double d = (q - p).norm();
  if (d < best.distance || (d == best.distance && f < best.face.value())) best = {Face(f), q, d};
}

std::array<long, 3> FaceGrid::cell(const Vec3& p) const {
  std::array<long, 3> c{};
  for (int a = 0; a < 3; ++a) {
    const double x = std::floor((p[a] - lo_[a]) / h_);
    c[static_cast<std::size_t>(a)] = std::clamp(std::isfinite(x) ? static_cast<long>(std::clamp(x, -1.0, 1e9)) : 0L, 0L, n_[a] - 1);
  }
  return c;
}

}  // namespace meshfit
