#include "meshfit/fit/continuity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "meshfit/fit/fit_patches.h"
#include "meshfit/fit/parametrize.h"

namespace meshfit {
namespace {

constexpr double degrees = 180.0 / std::numbers::pi;

//! Angle in degrees between two vectors (0 when either is zero).
double angle_between(const Vec3& a, const Vec3& b) {
  const double s = a.cross(b).norm(), c = a.dot(b);
  return s == 0 && c == 0 ? 0.0 : std::atan2(s, c) * degrees;
}

//! The halfedge from a to b, invalid when there is none.
Halfedge halfedge_between(const SurfaceMesh& mesh, Vertex a, Vertex b) {
  Halfedge found;
  mesh.for_each_outgoing(a, [&](Halfedge h) {
    if (!found.valid() && mesh.to_vertex(h) == b) found = h;
  });
  if (found.valid()) return found;
  // a on the boundary: the rotation stops there; the halfedge into a from b is then the other one.
  mesh.for_each_outgoing(b, [&](Halfedge h) {
    if (!found.valid() && mesh.to_vertex(h) == a) found = h;
  });
  return found;
}

//! The median of `values` (0 for none); reorders them.
double median(std::vector<double>& values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

//! The q-quantile (nearest rank) of sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size() - 1, k == 0 ? 0 : k - 1)];
}

//! A patch's corner: the patch, and its two sides' curves there.
struct PatchCorner {
  std::size_t patch;
  std::size_t curve_out, curve_in;  //!< the side starting at the corner, the side ending there
};

}  // namespace

const char* continuity_name(Continuity c) { return c == Continuity::g1 ? "g1" : "c0"; }

std::vector<std::vector<CurveSideRef>> curve_side_refs(const FitInput& input) {
  std::vector<std::vector<CurveSideRef>> sides(input.n_curves());
  for (std::size_t p = 0; p < input.n_patches(); ++p)
    for (int k = 0; k < 4; ++k) {
      const PatchSide& s = input.patch_sides[p][static_cast<std::size_t>(k)];
      sides[s.curve.index()].push_back({p, k, s.forward});
    }
  return sides;
}

std::vector<CurveClass> classify_curves(const SurfaceMesh& mesh, const FitInput& input, double crease_angle) {
  const auto sides = curve_side_refs(input);
  std::vector<CurveClass> classes(input.n_curves());
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    CurveClass& k = classes[c];
    k.sides = sides[c].size();
    if (k.sides != 2) continue;
    const auto& chain = input.curve_vertices[c];
    std::vector<double> angles;
    std::size_t sharp = 0;
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const Halfedge h = halfedge_between(mesh, chain[i], chain[i + 1]);
      if (!h.valid() || mesh.is_boundary(h)) continue;
      const double a = angle_between(mesh.face_normal(mesh.face(h)), mesh.face_normal(mesh.face(mesh.opposite(h))));
      angles.push_back(a);
      if (a > crease_angle) ++sharp;
    }
    k.crease = 2 * sharp > angles.size();
    k.dihedral = median(angles);
  }
  return classes;
}

std::vector<G1Curve> g1_curves(const SurfaceMesh& mesh, const FitInput& input, const std::vector<CurveClass>& classes) {
  const auto sides = curve_side_refs(input);
  // Patch corners by corner vertex.
  std::unordered_map<std::int32_t, std::vector<PatchCorner>> corners;
  auto start_vertex = [&](const PatchSide& s) {
    const auto& chain = input.curve_vertices[s.curve.index()];
    return s.forward ? chain.front() : chain.back();
  };
  for (std::size_t p = 0; p < input.n_patches(); ++p)
    for (std::size_t k = 0; k < 4; ++k) {
      const PatchSide& out = input.patch_sides[p][k];
      const PatchSide& in = input.patch_sides[p][(k + 3) % 4];
      corners[start_vertex(out).value()].push_back({p, out.curve.index(), in.curve.index()});
    }
  // The mesh's angle of each patch at a corner vertex: its faces' angles there.
  auto patch_angles = [&](Vertex v) {
    std::unordered_map<std::size_t, double> angle;
    mesh.for_each_outgoing(v, [&](Halfedge h) {
      const Vec3& x = mesh.position(v);
      const Vec3 a = mesh.position(mesh.to_vertex(h)) - x, b = mesh.position(mesh.from_vertex(mesh.prev(h))) - x;
      angle[input.face_patch[mesh.face(h).index()].index()] += angle_between(a, b) / degrees;
    });
    return angle;
  };
  // The scale l of curve c at corner vertex v, and which of the rows next to the corner have a
  // condition (see the file comment).
  struct CornerCondition {
    double scale;
    std::array<bool, 2> rows;
  };
  auto corner_scale = [&](std::size_t c, Vertex v) -> CornerCondition {
    const auto& around = corners.at(v.value());
    const auto angles = patch_angles(v);
    // From curve `from` through patch corner `via` to the patch's other curve at v.
    auto other_curve = [](const PatchCorner& pc, std::size_t from) { return pc.curve_out == from ? pc.curve_in : pc.curve_out; };
    auto corners_of = [&](std::size_t curve) {
      std::vector<std::size_t> found;
      for (std::size_t i = 0; i < around.size(); ++i)
        if (around[i].curve_out == curve || around[i].curve_in == curve) found.push_back(i);
      return found;
    };
    const std::vector<std::size_t> first = corners_of(c);
    std::size_t patches = 0;
    double theta = 0;
    bool cycle = false;
    for (std::size_t dir = 0; dir < first.size() && dir < 2 && !cycle; ++dir) {
      std::size_t curve = c, at = first[dir];
      for (std::size_t step = 0; step < around.size(); ++step) {
        ++patches;
        auto it = angles.find(around[at].patch);
        theta += it == angles.end() ? 0.0 : it->second;
        curve = other_curve(around[at], curve);
        if (curve == c) {
          cycle = true;
          break;
        }
        if (!classes[curve].smooth()) break;
        const std::vector<std::size_t> next = corners_of(curve);
        if (next.size() != 2) break;
        at = next[0] == at ? next[1] : next[0];
      }
    }
    if (cycle) return {2.0 * std::cos(2.0 * std::numbers::pi / static_cast<double>(patches)), {patches > 2, patches > 2}};
    const double alpha = std::clamp(theta / static_cast<double>(std::max<std::size_t>(patches, 1)), 0.05, std::numbers::pi - 0.05);
    return {2.0 * std::cos(alpha), {true, true}};
  };
  std::vector<G1Curve> result;
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    if (!classes[c].smooth()) continue;
    G1Curve g{c, sides[c][0], sides[c][1]};
    const CornerCondition start = corner_scale(c, input.curve_vertices[c].front()), end = corner_scale(c, input.curve_vertices[c].back());
    g.start_scale = start.scale;
    g.start_rows = start.rows;
    g.end_scale = end.scale;
    g.end_rows = end.rows;
    result.push_back(g);
  }
  return result;
}

QuadraticTerm g1_penalty(const ControlPointMap& map, const G1Curve& g, double weight) {
  const int n = static_cast<int>(map.curve[g.curve].size()), p = map.degree;
  QuadraticTerm term;
  // Unknowns: the curve's n control points, then each side's row next to it, in curve order.
  const auto un = static_cast<std::size_t>(n);
  term.unknowns.resize(3 * un);
  for (std::size_t i = 0; i < un; ++i) term.unknowns[i] = map.curve[g.curve][i];
  std::array<int, 2> across{};  // each side's knot spans across the curve
  for (std::size_t s = 0; s < 2; ++s) {
    const CurveSideRef& side = s == 0 ? g.a : g.b;
    const int n_u = map.n_u(side.patch), n_v = map.n_v(side.patch);
    across[s] = side_count(side.side + 1, n_u, n_v) - p;
    for (int i = 0; i < n; ++i) {
      const int j = side.forward ? i : n - 1 - i;
      const int local = side_control_point(side.side, j, n_u, n_v) + inward_offset(side.side, n_v);
      term.unknowns[(s + 1) * un + static_cast<std::size_t>(i)] = map.patch[side.patch][static_cast<std::size_t>(local)];
    }
  }
  // Each difference times its knot spans (over the largest of the three, so 1 when they agree): the
  // conditions on derivatives, whatever the counts of the two patches across and of the curve.
  const double top = std::max({across[0], across[1], n - p});
  const double ca = across[0] / top, cb = across[1] / top, cc = (n - p) / top;
  const std::size_t m = term.unknowns.size();
  term.matrix.assign(m * m, 0.0);
  // Row k: A_k + B_k - 2 C_k, minus the corner scale's leg at the two ends; none where the corner
  // has no condition there (a valence-2 corner: see the file comment).
  std::vector<double> row(m);
  const double w = weight / static_cast<double>(n);
  for (std::size_t k = 0; k < un; ++k) {
    const bool start = k == 0, end = k + 1 == un;
    if ((k == 0 && !g.start_rows[0]) || (k == 1 && !g.start_rows[1]) || (end && !g.end_rows[0]) || (k + 2 == un && !g.end_rows[1])) continue;
    std::fill(row.begin(), row.end(), 0.0);
    row[k] = -ca - cb;
    row[un + k] = ca;
    row[2 * un + k] = cb;
    if (start) row[0] += g.start_scale * cc, row[1] -= g.start_scale * cc;
    if (end) row[un - 1] += g.end_scale * cc, row[un - 2] -= g.end_scale * cc;
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = 0; b < m && row[a] != 0; ++b) term.matrix[a * m + b] += w * row[a] * row[b];
  }
  return term;
}

ContinuityReport measure_continuity(const PatchNetwork& network, const FitInput& input, const std::vector<CurveClass>& classes,
                                    Continuity continuity, double crease_angle) {
  ContinuityReport r;
  r.continuity = continuity;
  r.crease_angle = crease_angle;
  r.curves.resize(input.n_curves());
  const auto sides = curve_side_refs(input);
  std::vector<double> smooth;
  double worst_smooth = 0;  // the largest smooth curve's max_jump so far
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    if (sides[c].size() != 2) continue;
    CurveContinuity& cc = r.curves[c];
    cc.shared = true;
    cc.crease = classes[c].crease;
    cc.dihedral = classes[c].dihedral;
    std::vector<double> jumps;
    double largest_t = 0;  // the sample of the curve's largest jump
    for (int i = 0; i < continuity_samples_per_curve; ++i) {
      const double t = std::clamp(static_cast<double>(i) / (continuity_samples_per_curve - 1), continuity_corner_offset,
                                  1.0 - continuity_corner_offset);
      std::array<Vec3, 2> normal;
      for (std::size_t s = 0; s < 2; ++s) {
        const CurveSideRef& side = sides[c][s];
        const Vec2 uv = side_to_square(side.side, side.forward ? t : 1.0 - t);
        normal[s] = network.patches[side.patch].normal(uv.x(), uv.y());
      }
      jumps.push_back(angle_between(normal[0], normal[1]));
      if (jumps.size() == 1 || jumps.back() > cc.max_jump) cc.max_jump = jumps.back(), largest_t = t;
    }
    if (!cc.crease && (r.smooth_max_curve == static_cast<std::size_t>(-1) || cc.max_jump > worst_smooth)) {
      worst_smooth = cc.max_jump;
      r.smooth_max_curve = c;
      const CurveSideRef& side = sides[c][0];
      const Vec2 uv = side_to_square(side.side, side.forward ? largest_t : 1.0 - largest_t);
      r.smooth_max_point = network.patches[side.patch].evaluate(uv.x(), uv.y());
    }
    if (!cc.crease) smooth.insert(smooth.end(), jumps.begin(), jumps.end());
    cc.median_jump = median(jumps);
    if (cc.crease) {
      ++r.crease_curves;
      r.crease_max_difference = std::max(r.crease_max_difference, std::abs(cc.median_jump - cc.dihedral));
    } else {
      ++r.smooth_curves;
    }
  }
  std::sort(smooth.begin(), smooth.end());
  r.smooth_samples = smooth.size();
  r.smooth_median = quantile(smooth, 0.5);
  r.smooth_p95 = quantile(smooth, 0.95);
  r.smooth_max = smooth.empty() ? 0.0 : smooth.back();
  return r;
}

}  // namespace meshfit
