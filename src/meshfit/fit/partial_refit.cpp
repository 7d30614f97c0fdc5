#include "meshfit/fit/partial_refit.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>

#include <tbb/parallel_for.h>

#include "meshfit/core/assert.h"
#include "meshfit/core/stopwatch.h"
#include "meshfit/fit/fit_layout.h"
#include "meshfit/fit/patch_fitter.h"

namespace meshfit {
namespace {

using PositionBits = std::array<std::uint64_t, 3>;

PositionBits position_bits(const Vec3& x) {
  return {std::bit_cast<std::uint64_t>(x.x()), std::bit_cast<std::uint64_t>(x.y()), std::bit_cast<std::uint64_t>(x.z())};
}

std::uint64_t mix(std::uint64_t h, std::uint64_t x) {
  h ^= x + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h;
}

struct PositionHash {
  std::size_t operator()(const PositionBits& b) const { return mix(mix(mix(0, b[0]), b[1]), b[2]); }
};

std::vector<std::vector<Face>> faces_of_patches(const FitInput& input) {
  std::vector<std::vector<Face>> faces(input.n_patches());
  for (std::size_t f = 0; f < input.face_patch.size(); ++f) faces[input.face_patch[f].index()].emplace_back(f);
  return faces;
}

//! A patch's 4 side chains as positions, side 0 from corner 0 on.
using SideChains = std::array<std::vector<PositionBits>, 4>;

SideChains side_chains(const SurfaceMesh& mesh, const FitInput& input, std::size_t p) {
  SideChains chains;
  for (int k = 0; k < 4; ++k)
    for (const Vertex v : side_vertices(input, p, k)) chains[static_cast<std::size_t>(k)].push_back(position_bits(mesh.position(v)));
  return chains;
}

std::uint64_t chains_hash(const SideChains& chains) {
  std::uint64_t h = 0;
  for (const auto& chain : chains) {
    h = mix(h, chain.size());
    for (const PositionBits& b : chain) h = mix(h, PositionHash{}(b));
  }
  return h;
}

//! A patch's faces as position triples, each rotated to start at its smallest position (the
//! orientation kept), sorted: equal for two patches with the same faces however they are numbered.
std::vector<std::array<PositionBits, 3>> face_positions(const SurfaceMesh& mesh, const std::vector<Face>& faces) {
  std::vector<std::array<PositionBits, 3>> result;
  result.reserve(faces.size());
  for (const Face f : faces) {
    const auto vs = mesh.vertices(f);
    std::array<PositionBits, 3> t{position_bits(mesh.position(vs[0])), position_bits(mesh.position(vs[1])), position_bits(mesh.position(vs[2]))};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    result.push_back(t);
  }
  std::sort(result.begin(), result.end());
  return result;
}

//! Per new patch, the previous fit's patch it is unchanged from (-1: changed).
std::vector<std::int32_t> match_unchanged_patches(const LayoutFit& previous, const SurfaceMesh& mesh, const FitInput& input,
                                                  const std::vector<std::vector<Face>>& faces) {
  const SurfaceMesh& old_mesh = previous.cut.mesh;
  const FitInput& old_input = previous.input;
  const std::vector<std::vector<Face>> old_faces = faces_of_patches(old_input);
  std::vector<SideChains> old_chains(old_input.n_patches()), chains(input.n_patches());
  std::vector<std::uint64_t> old_hash(old_input.n_patches()), hash(input.n_patches());
  tbb::parallel_for(std::size_t{0}, old_input.n_patches(), [&](std::size_t q) {
    old_chains[q] = side_chains(old_mesh, old_input, q);
    old_hash[q] = chains_hash(old_chains[q]);
  });
  tbb::parallel_for(std::size_t{0}, input.n_patches(), [&](std::size_t p) {
    chains[p] = side_chains(mesh, input, p);
    hash[p] = chains_hash(chains[p]);
  });
  std::unordered_multimap<std::uint64_t, std::size_t> old_by_hash;
  for (std::size_t q = 0; q < old_input.n_patches(); ++q) old_by_hash.emplace(old_hash[q], q);
  // Candidates: the same side chains (at most one old patch has them: they bound it).
  std::vector<std::int32_t> match(input.n_patches(), -1);
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    const auto [begin, end] = old_by_hash.equal_range(hash[p]);
    for (auto it = begin; it != end && match[p] < 0; ++it)
      if (old_chains[it->second] == chains[p]) match[p] = static_cast<std::int32_t>(it->second);
  }
  // And the same faces.
  tbb::parallel_for(std::size_t{0}, input.n_patches(), [&](std::size_t p) {
    if (match[p] < 0) return;
    const auto& q_faces = old_faces[static_cast<std::size_t>(match[p])];
    if (q_faces.size() != faces[p].size() || face_positions(old_mesh, q_faces) != face_positions(mesh, faces[p])) match[p] = -1;
  });
  // One new patch per old one (two with the same sides and faces would be one patch twice).
  std::vector<char> taken(old_input.n_patches(), 0);
  for (std::int32_t& q : match)
    if (q >= 0 && taken[static_cast<std::size_t>(q)]++) q = -1;
  return match;
}

//! Marks as changed every patch around a vertex where the changed patches' faces meet in more than
//! one fan (they would not make a manifold sub mesh), until there is none.
void grow_past_pinched_vertices(const SurfaceMesh& mesh, const FitInput& input, std::vector<char>& changed) {
  for (bool grew = true; grew;) {
    grew = false;
    std::vector<char> flags;
    for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
      const Vertex v(static_cast<std::int32_t>(i));
      if (!mesh.vertex_halfedge(v).valid()) continue;
      flags.clear();
      mesh.for_each_outgoing(v, [&](Halfedge h) { flags.push_back(changed[input.face_patch[mesh.face(h).index()].index()]); });
      const bool boundary = mesh.is_boundary(v);
      std::size_t runs = 0;
      for (std::size_t k = 0; k < flags.size(); ++k) {
        const bool before = k > 0 ? flags[k - 1] : (boundary ? false : flags.back());
        if (flags[k] && !before) ++runs;
      }
      if (runs <= 1) continue;
      mesh.for_each_outgoing(v, [&](Halfedge h) { changed[input.face_patch[mesh.face(h).index()].index()] = 1; });
      grew = true;
    }
  }
}

//! The changed patches' faces as a mesh with their FitInput, and the curves they share with
//! unchanged patches fixed at those patches' previous control points.
struct SubProblem {
  SurfaceMesh mesh;
  FitInput input;
  FixedCurves fixed;
  std::vector<std::int32_t> patch;  //!< per sub patch, its new patch
  std::vector<std::int32_t> curve;  //!< per new curve id, its sub curve id (-1: not in the sub problem)
};

SubProblem sub_problem(const SurfaceMesh& mesh, const FitInput& input, const std::vector<std::vector<Face>>& faces,
                       const std::vector<char>& changed, const std::vector<std::int32_t>& match, const PatchNetwork& old_network) {
  SubProblem sub;
  std::vector<std::int32_t> sub_vertex(mesh.n_vertices(), -1);
  std::vector<Vec3> positions;
  std::vector<std::array<std::int32_t, 3>> triangles;
  auto vertex_of = [&](Vertex v) {
    std::int32_t& s = sub_vertex[v.index()];
    if (s < 0) {
      s = static_cast<std::int32_t>(positions.size());
      positions.push_back(mesh.position(v));
    }
    return s;
  };
  sub.curve.assign(input.n_curves(), -1);
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    if (!changed[p]) continue;
    const PatchId sp(static_cast<std::int32_t>(sub.patch.size()));
    sub.patch.push_back(static_cast<std::int32_t>(p));
    for (const Face f : faces[p]) {
      const auto vs = mesh.vertices(f);
      triangles.push_back({vertex_of(vs[0]), vertex_of(vs[1]), vertex_of(vs[2])});
      sub.input.face_patch.push_back(sp);
    }
    std::array<PatchSide, 4> sides;
    for (std::size_t k = 0; k < 4; ++k) {
      const PatchSide& s = input.patch_sides[p][k];
      std::int32_t& c = sub.curve[s.curve.index()];
      if (c < 0) {
        c = static_cast<std::int32_t>(sub.input.curve_vertices.size());
        std::vector<Vertex> chain;
        for (const Vertex v : input.curve_vertices[s.curve.index()]) chain.emplace_back(vertex_of(v));
        sub.input.curve_vertices.push_back(std::move(chain));
      }
      sides[k] = {CurveId(c), s.forward};
    }
    sub.input.patch_sides.push_back(sides);
  }
  sub.mesh = SurfaceMesh::from_triangles(std::move(positions), std::move(triangles));  // manifold: see grow_past_pinched_vertices
  // Fixed: a sub curve that is also a side of an unchanged patch, at that patch's boundary control
  // points (side k of the old patch is side k of the new one), in the curve's direction.
  sub.fixed.control_points.resize(sub.input.n_curves());
  const int n = old_network.map.uniform_count();
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    if (changed[p]) continue;
    const BSplineSurface& old = old_network.patches[static_cast<std::size_t>(match[p])];
    for (int k = 0; k < 4; ++k) {
      const PatchSide& s = input.patch_sides[p][static_cast<std::size_t>(k)];
      const std::int32_t c = sub.curve[s.curve.index()];
      if (c < 0) continue;
      auto& cps = sub.fixed.control_points[static_cast<std::size_t>(c)];
      cps.resize(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i)
        cps[static_cast<std::size_t>(s.forward ? i : n - 1 - i)] = old.control_points()[static_cast<std::size_t>(side_control_point(k, i, n))];
    }
  }
  return sub;
}

//! Swaps a curve report's corners (for a curve walked the other way).
CurveFitReport reversed(CurveFitReport r) {
  std::swap(r.start_distance, r.end_distance);
  return r;
}

}  // namespace

std::optional<PartialRefit> refit_changed_patches(const LayoutFit& previous, const SurfaceMesh& mesh, const FitInput& input,
                                                  const FitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const FitResult& old = previous.result;
  const std::size_t n_patches = input.n_patches();
  if (old.report.curves.size() != previous.input.n_curves() || old.report.patches.size() != previous.input.n_patches())
    return std::nullopt;
  // Held curves keep the previous counts, which a sub-fit of one count per side can only match
  // when the previous network had one count everywhere.
  if (old.network.map.uniform_count() == 0) return std::nullopt;

  // 1. Unchanged patches, and the changed ones grown to a manifold region.
  const std::vector<std::vector<Face>> faces = faces_of_patches(input);
  std::vector<std::int32_t> match = match_unchanged_patches(previous, mesh, input, faces);
  std::vector<char> changed(n_patches);
  for (std::size_t p = 0; p < n_patches; ++p) changed[p] = match[p] < 0;
  grow_past_pinched_vertices(mesh, input, changed);
  PartialRefit refit;
  refit.refitted = static_cast<std::size_t>(std::count(changed.begin(), changed.end(), 1));
  if (2 * refit.refitted > n_patches) return std::nullopt;
  for (std::size_t p = 0; p < n_patches; ++p)
    if (changed[p]) match[p] = -1;

  // 2. The changed patches' fit at the previous n, their shared curves fixed.
  const int n = old.report.control_points;
  SubProblem sub = sub_problem(mesh, input, faces, changed, match, old.network);
  FitOptions sub_options = options;
  sub_options.control_points = n;
  sub_options.tolerance.reset();
  // The sub-problem's mesh numbers its vertices anew, so its points at cut vertices count as data
  // too: the tolerance check below is the stricter for it.
  sub_options.data_vertices = static_cast<std::size_t>(-1);
  sub_options.progress = {};
  // The changed patches' corners on the held curves have only part of their fan in the sub-problem,
  // whose G1 conditions there would pull the free legs against the held ones (and the fit well past
  // a full fit's error): the changed patches are fitted C0.
  sub_options.continuity = Continuity::c0;
  FitResult part;
  if (refit.refitted > 0) part = fit_patches(sub.mesh, sub.input, sub_options, sub.fixed);

  // 3. The whole network: unchanged patches' control points copied, the changed ones' fitted.
  ControlPointMap map = number_control_points(input, n, options.degree);
  std::vector<Vec3> unknowns(map.n_unknowns);
  std::vector<char> set(map.n_unknowns, 0);
  std::vector<std::int32_t> sub_of(n_patches, -1);
  for (std::size_t sp = 0; sp < sub.patch.size(); ++sp) sub_of[static_cast<std::size_t>(sub.patch[sp])] = static_cast<std::int32_t>(sp);
  for (std::size_t p = 0; p < n_patches; ++p) {
    const BSplineSurface& from = changed[p] ? part.network.patches[static_cast<std::size_t>(sub_of[p])]
                                            : old.network.patches[static_cast<std::size_t>(match[p])];
    for (std::size_t a = 0; a < from.control_points().size(); ++a) {
      const auto g = static_cast<std::size_t>(map.patch[p][a]);
      MESHFIT_ENSURE(!set[g] || unknowns[g] == from.control_points()[a], "partial refit: a shared control point differs between its patches");
      unknowns[g] = from.control_points()[a];
      set[g] = 1;
    }
  }
  refit.result.network = make_patch_network(std::move(map), std::move(unknowns));

  // 4. The report over every patch: unchanged patches' and curves' from the previous fit.
  FitReport& r = refit.result.report;
  r.control_points = n;
  r.degree = options.degree;
  r.parametrization = options.parametrization;
  r.corrections = part.report.corrections;
  r.rms_history = part.report.rms_history;
  r.tried_control_points = {n};
  r.diagonal = old.report.diagonal;  // the same base mesh: the cut adds vertices on its edges only
  r.seconds = part.report.seconds;
  r.n_unknowns = refit.result.network.map.n_unknowns;
  r.patches.resize(n_patches);
  r.curves.resize(input.n_curves());
  for (std::size_t p = 0; p < n_patches; ++p) {
    const auto q = static_cast<std::size_t>(match[p]);
    r.patches[p] = changed[p] ? part.report.patches[static_cast<std::size_t>(sub_of[p])] : old.report.patches[q];
    r.flipped_faces += r.patches[p].flipped_faces;
    if (options.parametrization == Parametrization::automatic && r.patches[p].parametrization == Parametrization::harmonic) ++r.harmonic_fallbacks;
    for (std::size_t k = 0; k < 4 && !changed[p]; ++k) {
      const PatchSide& s = input.patch_sides[p][k];
      if (sub.curve[s.curve.index()] >= 0) continue;  // measured in the refit
      const PatchSide& old_side = previous.input.patch_sides[q][k];
      const CurveFitReport& cr = old.report.curves[old_side.curve.index()];
      r.curves[s.curve.index()] = s.forward == old_side.forward ? cr : reversed(cr);
    }
  }
  for (std::size_t c = 0; c < input.n_curves(); ++c)
    if (sub.curve[c] >= 0) r.curves[c] = part.report.curves[static_cast<std::size_t>(sub.curve[c])];
  summarize_patch_reports(input, r);
  summarize_fit_totals(input, r);  // every point once: inner points, curve points, corners
  for (const PatchFitReport& pr : r.patches) r.data_max_distance = std::max(r.data_max_distance, pr.data_max_distance);
  if (options.tolerance) {
    r.tolerance = options.absolute_tolerance ? *options.tolerance : *options.tolerance * r.diagonal;
    r.tolerance_met = r.data_max_distance <= *r.tolerance;
    if (!r.tolerance_met) return std::nullopt;
  }
  r.c0_gap = network_c0_gap(refit.result.network, input);
  r.continuity = measure_continuity(refit.result.network, input, classify_curves(mesh, input, options.crease_angle), options.continuity,
                                    options.crease_angle);
  r.continuity.g1_curves = part.report.continuity.g1_curves;
  r.seconds.total = seconds_since(t0);
  refit.fit_seconds = r.seconds.total;

  // 5. Deviation: a vertex all of whose patches are unchanged (the same ones, in the same order,
  //    as around the previous fit's vertex at its place) keeps its closest point; the others are
  //    projected as vertex_closest_points does.
  const auto t_dev = std::chrono::steady_clock::now();
  const SurfaceMesh& old_mesh = previous.cut.mesh;
  const std::size_t n_base = previous.fitted.base().n_vertices();
  std::unordered_map<PositionBits, std::int32_t, PositionHash> old_added;  // the cut's vertices on base edges
  for (std::size_t v = n_base; v < old_mesh.n_vertices(); ++v) {
    auto [it, inserted] = old_added.try_emplace(position_bits(old_mesh.positions()[v]), static_cast<std::int32_t>(v));
    if (!inserted) it->second = -1;  // two at one place: neither is matched
  }
  const auto old_patches_of = vertex_patches(old_mesh, previous.input);
  const auto patches_of = vertex_patches(mesh, input);
  std::vector<std::int32_t> new_of_old(previous.input.n_patches(), -1);
  for (std::size_t p = 0; p < n_patches; ++p)
    if (match[p] >= 0) new_of_old[static_cast<std::size_t>(match[p])] = static_cast<std::int32_t>(p);
  refit.closest.resize(mesh.n_vertices());
  std::vector<std::size_t> again;
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    std::int32_t ov = -1;
    if (v < n_base) ov = static_cast<std::int32_t>(v);
    else if (auto it = old_added.find(position_bits(mesh.positions()[v])); it != old_added.end()) ov = it->second;
    bool keep = ov >= 0 && static_cast<std::size_t>(ov) < old_mesh.n_vertices() && !patches_of[v].empty() &&
                old_patches_of[static_cast<std::size_t>(ov)].size() == patches_of[v].size();
    for (std::size_t i = 0; keep && i < patches_of[v].size(); ++i) {
      const std::size_t p = patches_of[v][i];
      keep = !changed[p] && static_cast<std::size_t>(match[p]) == old_patches_of[static_cast<std::size_t>(ov)][i];
    }
    if (keep) {
      refit.closest[v] = previous.closest[static_cast<std::size_t>(ov)];
      refit.closest[v].patch = static_cast<std::size_t>(new_of_old[refit.closest[v].patch]);
    } else {
      again.push_back(v);
    }
  }
  const std::vector<VertexClosestPoint> projected = closest_points_of_vertices(mesh, patches_of, refit.result.network, again);
  for (std::size_t i = 0; i < again.size(); ++i) refit.closest[again[i]] = projected[i];
  refit.deviation_seconds = seconds_since(t_dev);
  return refit;
}

}  // namespace meshfit
