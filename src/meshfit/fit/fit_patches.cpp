#include "meshfit/fit/fit_patches.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "meshfit/core/cancel.h"
#include "meshfit/core/error.h"
#include "meshfit/core/statistics.h"
#include "meshfit/core/stopwatch.h"
#include "meshfit/fit/deviation.h"
#include "meshfit/fit/vertex_index.h"
#include "meshfit/spline/knot_vector.h"
#include "meshfit/spline/uniform_basis.h"

namespace meshfit {

const char* refinement_name(Refinement r) { return r == Refinement::uniform ? "uniform" : "strips"; }

BSplineCurve PatchNetwork::curve(std::size_t c) const {
  std::vector<Vec3> cps;
  cps.reserve(map.curve[c].size());
  for (const std::int32_t g : map.curve[c]) cps.push_back(unknowns[static_cast<std::size_t>(g)]);
  return BSplineCurve::clamped_uniform(map.degree, std::move(cps));
}

FitPoints make_fit_points(const SurfaceMesh& mesh, const FitInput& input, const std::vector<PatchParametrization>& params,
                          const ControlPointMap& map, double min_points_per_control_point, std::size_t data_vertices) {
  FitPoints pts;
  const double factor = min_points_per_control_point;
  // Curve points: interior chain vertices, each corner once, and edge midpoints where the chain is sparse.
  std::unordered_set<std::int32_t> corner_done;
  pts.curve_begin.push_back(0);
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    if (!map.curve[c].empty()) {
      const auto n = static_cast<double>(map.curve[c].size());
      const auto& chain = input.curve_vertices[c];
      const std::vector<double> t = arc_length_parameters(mesh, chain);
      const std::size_t m = chain.size();
      auto add = [&](const Vec3& x, double tc, bool fixed, bool data) {
        pts.curve_positions.push_back(x);
        pts.curve_t.push_back(tc);
        pts.curve_fixed.push_back(fixed ? 1 : 0);
        pts.curve_data.push_back(data ? 1 : 0);
      };
      auto vertex = [&](Vertex v, double tc, bool fixed) { add(mesh.position(v), tc, fixed, v.index() < data_vertices); };
      if (corner_done.insert(chain.front().value()).second) vertex(chain.front(), 0.0, true);
      if (corner_done.insert(chain.back().value()).second) vertex(chain.back(), 1.0, true);
      for (std::size_t i = 1; i + 1 < m; ++i) vertex(chain[i], t[i], false);
      if (static_cast<double>(m) - 2.0 < factor * n)
        for (std::size_t i = 0; i + 1 < m; ++i)
          add(0.5 * (mesh.position(chain[i]) + mesh.position(chain[i + 1])), 0.5 * (t[i] + t[i + 1]), false, false);
    }
    pts.curve_begin.push_back(pts.curve_positions.size());
  }
  // Patch points: interior vertices, then centroids and interior-edge midpoints where sparse.
  std::size_t n_interior = 0;
  for (const PatchParametrization& pp : params) n_interior += pp.disk.vertices.size() - pp.disk.n_boundary;
  pts.patch_positions.reserve(n_interior);
  pts.patch_uv.reserve(n_interior);
  pts.patch_begin.push_back(0);
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    const PatchParametrization& pp = params[p];
    const PatchDisk& disk = pp.disk;
    for (std::size_t i = disk.n_boundary; i < disk.vertices.size(); ++i) {
      pts.patch_positions.push_back(mesh.position(disk.vertices[i]));
      pts.patch_uv.push_back(pp.uv[i]);
      pts.patch_data.push_back(disk.vertices[i].index() < data_vertices ? 1 : 0);
    }
    const double wanted = factor * map.n_u(p) * map.n_v(p);
    if (static_cast<double>(disk.vertices.size()) < wanted) {
      const detail::VertexIndex index(mesh.n_vertices(), disk.vertices);
      auto uv_of = [&](Vertex v) { return pp.uv[static_cast<std::size_t>(index[v])]; };
      for (const Face f : disk.faces) {
        const auto vs = mesh.vertices(f);
        pts.patch_positions.push_back(mesh.centroid(f));
        pts.patch_uv.push_back((uv_of(vs[0]) + uv_of(vs[1]) + uv_of(vs[2])) / 3.0);
        pts.patch_data.push_back(0);
      }
      if (static_cast<double>(disk.vertices.size() + disk.faces.size()) < wanted)
        for (const Face f : disk.faces)
          for (int k = 0; k < 3; ++k) {
            const Halfedge h = mesh.halfedge(f, k);
            const Halfedge o = mesh.opposite(h);
            // Each interior edge once: from the halfedge with the smaller index.
            if (!o.valid() || input.face_patch[mesh.face(o).index()].index() != p || o < h) continue;
            const Vertex a = mesh.from_vertex(h), b = mesh.to_vertex(h);
            pts.patch_positions.push_back(0.5 * (mesh.position(a) + mesh.position(b)));
            pts.patch_uv.push_back(0.5 * (uv_of(a) + uv_of(b)));
            pts.patch_data.push_back(0);
          }
    }
    pts.patch_begin.push_back(pts.patch_positions.size());
  }
  return pts;
}

namespace {


//! Side `side` of a patch surface as its boundary curve in the direction of the side's curve:
//! the surface's boundary row or column (bitwise, see BSplineSurface::boundary_curve), reversed
//! where the curve runs against the surface's parameter (sides 2 and 3 run against it; a backward
//! side once more).
BSplineCurve side_curve(const BSplineSurface& surface, int side, bool forward) {
  static constexpr std::array<SurfaceBoundary, 4> boundary{SurfaceBoundary::v_min, SurfaceBoundary::u_max,
                                                           SurfaceBoundary::v_max, SurfaceBoundary::u_min};
  BSplineCurve b = surface.boundary_curve(boundary[static_cast<std::size_t>(side)]);
  if ((side < 2) == forward) return b;
  std::vector<Vec3> reversed(b.control_points().rbegin(), b.control_points().rend());
  return BSplineCurve::clamped_uniform(b.degree(), std::move(reversed));
}

//! Distances of the points to the network; moves every free parameter to its closest point.
struct Projection {
  std::vector<double> patch_distance, curve_distance;
  double rms = 0, max = 0;
  double data_max = 0;  //!< over the data points
};

Projection project(const PatchNetwork& net, FitPoints& pts, const ClosestPointOptions& options) {
  Projection pr;
  pr.patch_distance.assign(pts.patch_positions.size(), 0.0);
  pr.curve_distance.assign(pts.curve_positions.size(), 0.0);
  const std::size_t n_patches = net.patches.size(), n_curves = pts.curve_begin.size() - 1;
  tbb::parallel_for(std::size_t{0}, n_patches, [&](std::size_t p) {
    const UniformSurface surface(net.patches[p]);
    tbb::parallel_for(pts.patch_begin[p], pts.patch_begin[p + 1], [&](std::size_t k) {
      const SurfaceClosestPoint cp = refine_closest_point(surface, pts.patch_positions[k], pts.patch_uv[k].x(),
                                                          pts.patch_uv[k].y(), options);
      pts.patch_uv[k] = Vec2(cp.u, cp.v);
      pr.patch_distance[k] = cp.distance;
    });
  });
  tbb::parallel_for(std::size_t{0}, n_curves, [&](std::size_t c) {
    if (pts.curve_begin[c] == pts.curve_begin[c + 1]) return;
    const BSplineCurve curve = net.curve(c);
    tbb::parallel_for(pts.curve_begin[c], pts.curve_begin[c + 1], [&](std::size_t k) {
      if (pts.curve_fixed[k]) {
        pr.curve_distance[k] = (curve.evaluate(pts.curve_t[k]) - pts.curve_positions[k]).norm();
        return;
      }
      const CurveClosestPoint cp = refine_closest_point(curve, pts.curve_positions[k], pts.curve_t[k], options);
      pts.curve_t[k] = cp.u;
      pr.curve_distance[k] = cp.distance;
    });
  });
  const MaxRms m = max_rms({pr.patch_distance, pr.curve_distance});
  pr.max = m.max;
  pr.rms = m.rms;
  for (std::size_t k = 0; k < pts.patch_data.size(); ++k)
    if (pts.patch_data[k]) pr.data_max = std::max(pr.data_max, pr.patch_distance[k]);
  for (std::size_t k = 0; k < pts.curve_data.size(); ++k)
    if (pts.curve_data[k]) pr.data_max = std::max(pr.data_max, pr.curve_distance[k]);
  return pr;
}

//! The over-relaxed parameters of the next refit: each free parameter from its value before the
//! last projection (`earlier`) moved w times the way the projection moved it, clamped to the
//! domain. Held curve points (corners, fixed curves) do not move.
void relax_parameters(FitPoints& pts, const std::vector<Vec2>& earlier_uv, const std::vector<double>& earlier_t, double w) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pts.patch_uv.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Vec2 x = earlier_uv[i] + w * (pts.patch_uv[i] - earlier_uv[i]);
      pts.patch_uv[i] = Vec2(std::clamp(x.x(), 0.0, 1.0), std::clamp(x.y(), 0.0, 1.0));
    }
  });
  for (std::size_t i = 0; i < pts.curve_t.size(); ++i)
    if (!pts.curve_fixed[i]) pts.curve_t[i] = std::clamp(earlier_t[i] + w * (pts.curve_t[i] - earlier_t[i]), 0.0, 1.0);
}

void check_options(const FitOptions& o) {
  std::ostringstream m;
  if (o.degree < 1 || o.degree > max_spline_degree) m << "degree must be in 1.." << max_spline_degree;
  else if (o.control_points < o.degree + 1) m << "control points per side must be at least degree + 1 = " << o.degree + 1;
  else if (o.tolerance && !(*o.tolerance > 0)) m << "tolerance must be positive";
  else if (o.tolerance && o.max_control_points < o.control_points) m << "max control points must be at least control points";
  else if (!(o.smoothing >= 0 && o.smoothing <= FitOptions::max_smoothing)) m << "smoothing must be from 0 to " << FitOptions::max_smoothing;
  else if (o.fairness_rounds < 0 || o.fairness_rounds > FitOptions::max_fairness_rounds)
    m << "fairness rounds must be from 0 to " << FitOptions::max_fairness_rounds;
  else if (o.fairness_rounds > 0 && !(o.fairness_step > 1 && o.fairness_step <= 1e3)) m << "the fairness step must be above 1 and at most 1000";
  else if (o.fairness_rounds > 0 && !(o.bulge_ratio >= 1 && std::isfinite(o.bulge_ratio))) m << "the bulge ratio must be at least 1";
  else if (o.fairness_rounds > 0 && !(o.bulge_floor >= 0 && o.bulge_floor < 1)) m << "the bulge floor must be from 0 to below 1";
  else if (o.max_corrections < 0) m << "max corrections must be >= 0";
  else if (!(o.relaxation >= 1.0 && o.relaxation <= 2.0)) m << "relaxation must be in [1, 2]";
  else if (!(o.crease_angle > 0 && o.crease_angle < 180)) m << "crease angle must be in (0, 180) degrees";
  else if (!(o.g1_weight > 0) || !std::isfinite(o.g1_weight)) m << "G1 weight must be finite and positive";
  if (!m.str().empty()) throw InvalidInputError("fit options: " + m.str());
}

}  // namespace

PatchNetwork make_patch_network(ControlPointMap map, std::vector<Vec3> unknowns) {
  PatchNetwork net;
  net.map = std::move(map);
  net.unknowns = std::move(unknowns);
  for (std::size_t p = 0; p < net.map.patch.size(); ++p) {
    std::vector<Vec3> cps;
    cps.reserve(net.map.patch[p].size());
    for (const std::int32_t g : net.map.patch[p]) cps.push_back(net.unknowns[static_cast<std::size_t>(g)]);
    net.patches.push_back(BSplineSurface::clamped_uniform(net.map.degree, net.map.n_u(p), net.map.n_v(p), std::move(cps)));
  }
  return net;
}

double network_c0_gap(const PatchNetwork& network, const FitInput& input, const std::vector<std::vector<double>>& curve_t) {
  const std::vector<std::vector<CurveSideRef>> curve_sides = curve_side_refs(input);
  double gap = 0;
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    if (curve_sides[c].empty()) continue;
    std::vector<double> ts = c < curve_t.size() ? curve_t[c] : std::vector<double>{};
    for (int i = 0; i <= 32; ++i) ts.push_back(i / 32.0);
    const BSplineCurve curve = network.curve(c);
    for (const CurveSideRef& s : curve_sides[c]) {
      const BSplineCurve side = side_curve(network.patches[s.patch], s.side, s.forward);
      for (const double t : ts) gap = std::max(gap, (side.evaluate(t) - curve.evaluate(t)).norm());
    }
  }
  return gap;
}

namespace {

//! The fixed unknowns of `fixed` under `map`.
//! \throw InvalidInputError as fit_patches.
FixedUnknowns fixed_unknowns(const FitInput& input, const ControlPointMap& map, const FixedCurves& fixed) {
  FixedUnknowns result;
  if (fixed.empty()) return result;
  std::ostringstream m;
  if (fixed.control_points.size() > input.n_curves())
    m << "fixed curves: " << fixed.control_points.size() << " entries for " << input.n_curves() << " curve ids";
  std::vector<std::int32_t> where(map.n_unknowns, -1);  // unknown -> index in result
  for (std::size_t c = 0; c < fixed.control_points.size() && m.str().empty(); ++c) {
    const auto& cps = fixed.control_points[c];
    if (cps.empty()) continue;
    if (map.curve[c].empty()) {
      m << "fixed curves: curve " << c << " is not a side of any patch";
      break;
    }
    if (cps.size() != map.curve[c].size()) {
      m << "fixed curves: curve " << c << " has " << cps.size() << " control points, the fit " << map.curve[c].size();
      break;
    }
    for (std::size_t k = 0; k < cps.size(); ++k) {
      const std::int32_t g = map.curve[c][k];
      if (!cps[k].allFinite()) {
        m << "fixed curves: curve " << c << " control point " << k << " is not finite";
        break;
      }
      std::int32_t& w = where[static_cast<std::size_t>(g)];
      if (w < 0) {
        w = static_cast<std::int32_t>(result.unknowns.size());
        result.unknowns.push_back(g);
        result.values.push_back(cps[k]);
      } else if (result.values[static_cast<std::size_t>(w)] != cps[k]) {
        m << "fixed curves: curve " << c << " gives its " << (k == 0 ? "start" : "end")
          << " corner another control point than a fixed curve before it";
        break;
      }
    }
  }
  if (!m.str().empty()) throw InvalidInputError(m.str());
  return result;
}

}  // namespace

void summarize_patch_reports(const FitInput& input, FitReport& report) {
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    PatchFitReport& pr = report.patches[p];
    double sum2 = pr.inner_rms_distance * pr.inner_rms_distance * static_cast<double>(pr.n_inner_points);
    pr.n_points = pr.n_inner_points;
    pr.max_distance = pr.inner_max_distance;
    for (const PatchSide& s : input.patch_sides[p]) {
      const CurveFitReport& cr = report.curves[s.curve.index()];
      const double corner = s.forward ? cr.start_distance : cr.end_distance;  // the side's first corner
      sum2 += cr.rms_distance * cr.rms_distance * static_cast<double>(cr.n_points) + corner * corner;
      pr.n_points += cr.n_points + 1;
      pr.max_distance = std::max({pr.max_distance, cr.max_distance, corner});
    }
    pr.rms_distance = pr.n_points ? std::sqrt(sum2 / static_cast<double>(pr.n_points)) : 0.0;
  }
}

double bounding_box_diagonal(const SurfaceMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const Vec3& x : mesh.positions()) box.extend(x);
  return box.isEmpty() ? 0.0 : box.diagonal().norm();
}

void summarize_fit_totals(const FitInput& input, FitReport& report) {
  report.n_points = 0;
  report.max_distance = 0;
  double sum2 = 0;
  auto add = [&](std::size_t count, double max, double rms) {
    report.n_points += count;
    report.max_distance = std::max(report.max_distance, max);
    sum2 += rms * rms * static_cast<double>(count);
  };
  for (const PatchFitReport& pr : report.patches) add(pr.n_inner_points, pr.inner_max_distance, pr.inner_rms_distance);
  std::unordered_set<std::int32_t> corners_done;
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    if (input.curve_vertices[c].empty()) continue;
    const CurveFitReport& cr = report.curves[c];
    add(cr.n_points, cr.max_distance, cr.rms_distance);
    if (corners_done.insert(input.curve_vertices[c].front().value()).second) add(1, cr.start_distance, cr.start_distance);
    if (corners_done.insert(input.curve_vertices[c].back().value()).second) add(1, cr.end_distance, cr.end_distance);
  }
  report.rms_distance = report.n_points ? std::sqrt(sum2 / static_cast<double>(report.n_points)) : 0.0;
}

namespace {

//! Per patch, the largest distance of its data points: inside it and on its four sides (corners included).
std::vector<double> patch_data_max_distances(const FitInput& input, const FitPoints& pts, const Projection& pr) {
  std::vector<double> curve_max(input.n_curves(), 0.0), patch_max(input.n_patches(), 0.0);
  for (std::size_t c = 0; c < input.n_curves(); ++c)
    for (std::size_t k = pts.curve_begin[c]; k < pts.curve_begin[c + 1]; ++k)
      if (pts.curve_data[k]) curve_max[c] = std::max(curve_max[c], pr.curve_distance[k]);
  // A corner's point is on the first curve that ends there: give it to every curve that ends there.
  std::unordered_map<std::int32_t, double> corner_max;
  for (std::size_t c = 0; c < input.n_curves(); ++c)
    for (std::size_t k = pts.curve_begin[c]; k < pts.curve_begin[c + 1]; ++k)
      if (pts.curve_fixed[k] && pts.curve_data[k]) {
        const Vertex v = pts.curve_t[k] == 0.0 ? input.curve_vertices[c].front() : input.curve_vertices[c].back();
        double& m = corner_max[v.value()];
        m = std::max(m, pr.curve_distance[k]);
      }
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    if (input.curve_vertices[c].empty()) continue;
    for (const Vertex v : {input.curve_vertices[c].front(), input.curve_vertices[c].back()})
      if (auto it = corner_max.find(v.value()); it != corner_max.end()) curve_max[c] = std::max(curve_max[c], it->second);
  }
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    for (std::size_t k = pts.patch_begin[p]; k < pts.patch_begin[p + 1]; ++k)
      if (pts.patch_data[k]) patch_max[p] = std::max(patch_max[p], pr.patch_distance[k]);
    for (const PatchSide& s : input.patch_sides[p]) patch_max[p] = std::max(patch_max[p], curve_max[s.curve.index()]);
  }
  return patch_max;
}

}  // namespace

FitResult fit_patches(const SurfaceMesh& mesh, const FitInput& input, const FitOptions& options, const FixedCurves& fixed) {
  const auto t_start = std::chrono::steady_clock::now();
  check_options(options);
  validate_fit_input(mesh, input);
  if (options.tolerance && !fixed.empty())
    throw InvalidInputError("fixed curves: a tolerance would raise the control points, which fixed curves cannot follow; fit them without one");
  FitReport report;
  report.degree = options.degree;
  report.parametrization = options.parametrization;
  report.relaxation = options.relaxation;
  report.diagonal = bounding_box_diagonal(mesh);

  // Initial parameters, per patch (independent of n).
  const auto t_param = std::chrono::steady_clock::now();
  std::vector<std::vector<Face>> faces(input.n_patches());
  for (std::size_t f = 0; f < input.face_patch.size(); ++f) faces[input.face_patch[f].index()].emplace_back(f);
  std::vector<PatchParametrization> params(input.n_patches());
  const ParametrizeOptions popts{.method = options.parametrization};
  tbb::parallel_for(std::size_t{0}, input.n_patches(), [&](std::size_t p) {
    params[p] = parametrize_patch(mesh, input, p, patch_disk(mesh, input, p, std::move(faces[p])), popts);
  });
  for (const auto& pp : params) report.flipped_faces += pp.flipped_faces;
  report.seconds.parametrization = seconds_since(t_param);
  throw_if_cancelled(options.cancel);

  // Which patch sides each curve is.
  const std::vector<std::vector<CurveSideRef>> curve_sides = curve_side_refs(input);

  // Smooth curves and, for G1, their conditions (independent of n).
  const std::vector<CurveClass> classes = classify_curves(mesh, input, options.crease_angle);
  const bool g1 = options.continuity == Continuity::g1;
  const std::vector<G1Curve> g1_conditions = g1 ? g1_curves(mesh, input, classes) : std::vector<G1Curve>{};

  if (options.tolerance) report.tolerance = options.absolute_tolerance ? *options.tolerance : *options.tolerance * report.diagonal;
  // Control points per strip: all options.control_points at first; a tolerance raises them.
  const CurveStrips strips = curve_strips(input);
  std::vector<int> counts(strips.count, options.control_points);
  FitResult result;
  FitPoints final_points;
  Projection final_projection;
  for (;;) {
    ControlPointMap map = number_control_points(input, strips, counts, options.degree, g1 ? 2 : 1);
    report.tried_control_points.push_back(map.max_count());
    // With a tolerance, the vertices alone: see FitOptions::min_points_per_control_point.
    const double extra = report.tolerance ? 0.0 : options.min_points_per_control_point;
    FitPoints pts = make_fit_points(mesh, input, params, map, extra, options.data_vertices);
    FixedUnknowns held = fixed_unknowns(input, map, fixed);
    std::vector<QuadraticTerm> penalties;
    for (const G1Curve& g : g1_conditions) {
      const auto points_of = [&](std::size_t p) { return static_cast<double>(pts.patch_begin[p + 1] - pts.patch_begin[p]); };
      penalties.push_back(g1_penalty(map, g, options.g1_weight * (points_of(g.a.patch) + points_of(g.b.patch))));
    }
    PatchFitter fitter(std::move(map), pts, options.smoothing, std::move(held), std::move(penalties), report.tolerance ? 1.0 : 0.0);
    fitter.set_cancel(options.cancel);
    auto fit_once = [&](FitPoints& at) {
      throw_if_cancelled(options.cancel);
      std::vector<Vec3> x = fitter.solve(at);
      report.seconds.assembly += fitter.assembly_seconds();
      report.seconds.solve += fitter.solve_seconds();
      PatchNetwork net = make_patch_network(fitter.map(), std::move(x));
      const auto t_proj = std::chrono::steady_clock::now();
      Projection pr = project(net, at, options.projection);
      report.seconds.projection += seconds_since(t_proj);
      return std::pair{std::move(net), std::move(pr)};
    };
    // Parameter corrections (paper 3.3) as long as they help: each projects the points on the last
    // fit and fits again; a refit no better than the one before is dropped with its parameters.
    // With relaxation the step from the fit before is extrapolated; an overshoot repeats the
    // correction from the projections, and the rest go without relaxation. `history` is given for
    // the fit's own corrections (not a fairness round's): it gets each kept rms, and progress is
    // reported along them.
    struct Corrections {
      int done = 0;
      int retries = 0;
    };
    auto correct = [&](PatchNetwork& net, Projection& pr, FitPoints& at, bool relax, std::vector<double>* history) {
      Corrections c;
      // With relaxation, the parameters of the fit before the last one, as the last projection left
      // them: the start of the step that relaxation extrapolates (kept only while relaxing).
      std::vector<Vec2> earlier_uv;
      std::vector<double> earlier_t;
      for (int k = 1; k <= options.max_corrections; ++k) {
        // The projected parameters, put back if the refit is no better (the points stay).
        std::vector<Vec2> kept_uv = at.patch_uv;
        std::vector<double> kept_t = at.curve_t;
        const bool relaxed = relax && k > 1;
        if (relaxed) relax_parameters(at, earlier_uv, earlier_t, options.relaxation);
        auto [next_net, next_pr] = fit_once(at);
        if (!(next_pr.rms <= pr.rms) && relaxed) {
          ++c.retries;
          relax = false;
          at.patch_uv = kept_uv;
          at.curve_t = kept_t;
          std::tie(next_net, next_pr) = fit_once(at);
        }
        if (history && options.progress) options.progress(static_cast<double>(k) / options.max_corrections);
        if (!(next_pr.rms <= pr.rms)) {  // no better: keep the previous fit
          at.patch_uv = std::move(kept_uv);
          at.curve_t = std::move(kept_t);
          break;
        }
        if (relax) {
          earlier_uv = std::move(kept_uv);
          earlier_t = std::move(kept_t);
        }
        const bool small_gain = pr.rms - next_pr.rms < options.min_improvement * pr.rms;
        net = std::move(next_net);
        pr = std::move(next_pr);
        if (history) history->push_back(pr.rms);
        c.done = k;
        if (small_gain) break;
      }
      return c;
    };
    if (options.progress) options.progress(0.0);
    auto [net, pr] = fit_once(pts);
    std::vector<double> history{pr.rms};
    const Corrections corrections = correct(net, pr, pts, options.relaxation != 1.0, &history);
    // Fairness that follows the data: raise the weight of the patches that bulge, refit, keep the best round.
    std::vector<double> scale(input.n_patches(), 1.0);
    FitReport::Fairness fairness;
    if (options.fairness_rounds > 0 && options.smoothing > 0) {
      struct Round {
        PatchNetwork net;
        Projection pr;
        FitPoints pts;
        std::vector<double> scale;
        std::vector<double> surface_max;
      };
      std::optional<Round> best;
      double best_score = std::numeric_limits<double>::infinity();
      const double floor = options.bulge_floor * report.diagonal;
      for (int round = 0;; ++round) {
        throw_if_cancelled(options.cancel);
        SurfaceToMesh sm = surface_to_mesh(mesh, net);
        if (const double score = std::max(sm.max, pr.max); score < best_score) {
          best_score = score;
          best = Round{net, pr, pts, scale, std::move(sm.patch_max)};
          fairness.kept = round;
        }
        if (round == options.fairness_rounds) break;
        const std::vector<double>& surface_max = fairness.kept == round ? best->surface_max : sm.patch_max;
        std::size_t bulging = 0;
        for (std::size_t p = 0; p < input.n_patches(); ++p) {
          double point_max = 0;
          for (std::size_t k = pts.patch_begin[p]; k < pts.patch_begin[p + 1]; ++k) point_max = std::max(point_max, pr.patch_distance[k]);
          if (surface_max[p] > options.bulge_ratio * point_max && surface_max[p] > floor) {
            fitter.scale_fairness(p, options.fairness_step);
            scale[p] *= options.fairness_step;
            ++bulging;
          }
        }
        if (bulging == 0) break;
        fairness.rounds = round + 1;
        std::tie(net, pr) = fit_once(pts);
        correct(net, pr, pts, false, nullptr);
      }
      net = std::move(best->net);
      pr = std::move(best->pr);
      pts = std::move(best->pts);
      scale = std::move(best->scale);
      report.patches.resize(input.n_patches());
      for (std::size_t p = 0; p < input.n_patches(); ++p) {
        report.patches[p].surface_to_mesh_max = best->surface_max[p];
        report.patches[p].fairness_scale = scale[p];
      }
      fairness.raised_patches = static_cast<std::size_t>(std::count_if(scale.begin(), scale.end(), [](double x) { return x != 1.0; }));
    }
    report.fairness = fairness;
    result.network = std::move(net);
    final_points = std::move(pts);
    final_projection = std::move(pr);
    report.control_points = result.network.map.max_count();
    report.uniform = result.network.map.uniform_count() > 0;
    report.strips = strips.count;
    report.corrections = corrections.done;
    report.relaxation_retries = corrections.retries;
    report.rms_history = std::move(history);
    if (!report.tolerance || final_projection.data_max <= *report.tolerance) break;
    // The next counts: per strip, predicted from the convergence order (degree + 1) and the worst
    // ratio of distance to tolerance over its patches (every strip the worst patch's, when uniform),
    // at least one more, at most twice as many; strips without a patch over the tolerance stay.
    std::vector<double> strip_ratio(strips.count, 0.0);
    const std::vector<double> patch_max = patch_data_max_distances(input, final_points, final_projection);
    for (std::size_t p = 0; p < input.n_patches(); ++p) {
      const double ratio = (options.refinement == Refinement::uniform ? final_projection.data_max : patch_max[p]) / *report.tolerance;
      for (int d = 0; d < 2; ++d) {
        double& r = strip_ratio[static_cast<std::size_t>(strips.strip[input.patch_sides[p][static_cast<std::size_t>(d)].curve.index()])];
        r = std::max(r, ratio);
      }
    }
    bool raised = false;
    for (std::size_t k = 0; k < strips.count; ++k) {
      int& n = counts[k];
      if (!(strip_ratio[k] > 1) || n >= options.max_control_points) continue;
      const int predicted = static_cast<int>(std::ceil(1.1 * n * std::pow(strip_ratio[k], 1.0 / (options.degree + 1))));
      n = std::min(options.max_control_points, std::clamp(predicted, n + 1, 2 * n));
      raised = true;
    }
    if (!raised) {
      report.tolerance_met = false;
      break;
    }
  }

  // Report.
  report.n_points = final_points.size();
  report.n_unknowns = result.network.map.n_unknowns;
  report.max_distance = final_projection.max;
  report.rms_distance = final_projection.rms;
  report.data_max_distance = final_projection.data_max;
  report.patches.resize(input.n_patches());
  report.curves.resize(input.n_curves());
  std::vector<double> inner2(input.n_patches(), 0.0), curve2(input.n_curves(), 0.0);
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    PatchFitReport& pr = report.patches[p];
    pr.flipped_faces = params[p].flipped_faces;
    pr.parametrization = params[p].method;
    pr.coons_flipped_faces = params[p].coons_flipped_faces;
    if (options.parametrization == Parametrization::automatic && params[p].method == Parametrization::harmonic) ++report.harmonic_fallbacks;
    for (std::size_t k = final_points.patch_begin[p]; k < final_points.patch_begin[p + 1]; ++k) {
      const double d = final_projection.patch_distance[k];
      inner2[p] += d * d, pr.inner_max_distance = std::max(pr.inner_max_distance, d), ++pr.n_inner_points;
    }
    pr.inner_rms_distance = pr.n_inner_points ? std::sqrt(inner2[p] / static_cast<double>(pr.n_inner_points)) : 0.0;
  }
  // Curves: their points without the corners (fixed, t 0 or 1), and each corner's distance.
  std::unordered_map<std::int32_t, double> corner_distance;
  for (std::size_t c = 0; c < input.n_curves(); ++c)
    for (std::size_t k = final_points.curve_begin[c]; k < final_points.curve_begin[c + 1]; ++k) {
      const double d = final_projection.curve_distance[k];
      if (final_points.curve_fixed[k]) {
        corner_distance[(final_points.curve_t[k] == 0.0 ? input.curve_vertices[c].front() : input.curve_vertices[c].back()).value()] = d;
        continue;
      }
      CurveFitReport& cr = report.curves[c];
      curve2[c] += d * d, cr.max_distance = std::max(cr.max_distance, d), ++cr.n_points;
    }
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    CurveFitReport& cr = report.curves[c];
    cr.rms_distance = cr.n_points ? std::sqrt(curve2[c] / static_cast<double>(cr.n_points)) : 0.0;
    if (curve_sides[c].empty()) continue;
    cr.start_distance = corner_distance.at(input.curve_vertices[c].front().value());
    cr.end_distance = corner_distance.at(input.curve_vertices[c].back().value());
  }
  summarize_patch_reports(input, report);
  {
    const std::vector<double> data_max = patch_data_max_distances(input, final_points, final_projection);
    for (std::size_t p = 0; p < input.n_patches(); ++p) report.patches[p].data_max_distance = data_max[p];
  }

  // C0 gap: each side's boundary curve of its patch, taken in the curve's own direction, against the
  // network's curve, at the curve points' parameters and uniform samples.
  std::vector<std::vector<double>> curve_t(input.n_curves());
  for (std::size_t c = 0; c < input.n_curves(); ++c)
    curve_t[c].assign(final_points.curve_t.begin() + static_cast<std::ptrdiff_t>(final_points.curve_begin[c]),
                      final_points.curve_t.begin() + static_cast<std::ptrdiff_t>(final_points.curve_begin[c + 1]));
  report.c0_gap = network_c0_gap(result.network, input, curve_t);
  report.continuity = measure_continuity(result.network, input, classes, options.continuity, options.crease_angle);
  report.continuity.g1_curves = g1_conditions.size();
  report.seconds.total = seconds_since(t_start);
  result.report = std::move(report);
  return result;
}

}  // namespace meshfit
