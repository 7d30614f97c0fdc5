#include "meshfit/fit/fit_layout.h"

#include <algorithm>
#include <tuple>
#include <utility>

#include "meshfit/core/stopwatch.h"
#include "meshfit/fit/partial_refit.h"
#include "meshfit/layout/edit_transaction.h"
#include "meshfit/layout/layout_json.h"

namespace meshfit {
namespace {

auto fit_key(const FitOptions& o) {
  return std::tie(o.degree, o.control_points, o.tolerance, o.absolute_tolerance, o.refinement, o.max_control_points, o.parametrization, o.smoothing,
                  o.max_corrections, o.min_improvement, o.relaxation, o.min_points_per_control_point, o.projection, o.continuity,
                  o.crease_angle, o.g1_weight, o.fairness_rounds, o.bulge_ratio, o.fairness_step, o.bulge_floor);
}

auto quadrangulate_key(const QuadrangulateOptions& o) {
  return std::tie(o.merge, o.walk_triangles, o.split_all, o.keep_corners_in_three, o.crease_angle, o.smooth, o.max_length_ratio, o.max_embedded_faces);
}

//! Adds the time since `since` to a stage of both clocks.
void add_time(LayoutFit& fit, double FitStageSeconds::*stage, const Stopwatch& since) {
  fit.wall.*stage += since.wall_seconds();
  fit.cpu.*stage += since.cpu_seconds();
}

void announce(const FitLayoutOptions& options, std::string_view stage) {
  if (options.stage) options.stage(stage);
}

//! The first stage of fit_layout: `layout` made all quads in `fit` (quads, quads_text,
//! quadrangulation, merged_paths; quads_text when `keep_text`, for a later fit to compare), pairing
//! triangles as `previous` did where it can. Returns the cut made while checking the quads.
CutLayout make_quads(LayoutFit& fit, const PatchLayout& layout, const FitLayoutOptions& options, const LayoutFit* previous, bool keep_text) {
  announce(options, "quadrangulate");
  const Stopwatch t;
  fit.quads = layout;
  QuadrangulateOptions quad_options = options.quadrangulate;
  if (previous && !previous->merged_paths.empty() && previous->quads.base_ptr() == layout.base_ptr())
    quad_options.prefer_merge_across = [previous](const PatchLayout& l, CurveId k) {
      return std::find(previous->merged_paths.begin(), previous->merged_paths.end(), curve_positions(l, k)) != previous->merged_paths.end();
    };
  std::optional<CutLayout> cut;
  fit.quadrangulation = quadrangulate(fit.quads, quad_options, &cut);
  fit.merged_paths.clear();
  for (const CurveId k : fit.quadrangulation.merged_across) fit.merged_paths.push_back(curve_positions(layout, k));
  if (keep_text) fit.quads_text = layout_to_text(fit.quads);
  add_time(fit, &FitStageSeconds::quadrangulate, t);
  return cut ? std::move(*cut) : fit.quads.cut();
}

//! The deviation of the input layout's mesh vertices (the first ones of the cut mesh), and of the
//! surfaces from the input layout's mesh.
void summarize_deviation(LayoutFit& fit, std::size_t input_vertices) {
  fit.deviation_vertices = std::min(input_vertices, fit.closest.size());
  const std::vector<double> d = fit.vertex_distances();
  fit.deviation = max_rms(d);
  fit.surface_to_mesh = surface_to_mesh(fit.quads.base(), fit.result.network);
}

//! Whether `previous` is a fit of the same options on the same mesh as `options` and `quads`: what
//! reuse and the partial refit need.
bool fits_alike(const LayoutFit* previous, const FitLayoutOptions& options, const PatchLayout& quads) {
  return previous && same_fit(previous->options, options) && previous->quads.base_ptr() == quads.base_ptr();
}

//! The stages after make_quads: subdivision, cut, fit (with the tolerance's subdivisions), deviation.
void fit_quads(LayoutFit& fit, CutLayout cut, std::size_t input_vertices, const FitLayoutOptions& options, const LayoutFit* previous) {
  FitOptions fit_options = options.fit;
  fit_options.data_vertices = input_vertices;  // the cut's vertices after them are on the input's faces
  FitOptions fixed_n = fit_options;
  fixed_n.tolerance.reset();
  fit.fitted = fit.quads;
  std::optional<CutLayout> fitted_cut = std::move(cut);
  auto subdivide = [&] {
    announce(options, "subdivide");
    const Stopwatch t;
    subdivide_layout(fit.fitted, {}, &fitted_cut);  // the new layout's cut; both unchanged when refused
    ++fit.subdivisions;
    add_time(fit, &FitStageSeconds::subdivide, t);
  };
  for (int i = 0; i < options.subdivide; ++i) subdivide();

  // Only the changed patches, at the previous fit's n and subdivisions, when the previous fit is of
  // the same options on the same mesh (partial_refit.h); else, or when that is not worth it, all.
  // The cut of the layout to fit (made when subdivision did not hand it over) and its fit input.
  auto cut_stage = [&] {
    announce(options, "cut");
    const Stopwatch t;
    if (!fitted_cut) fitted_cut = fit.fitted.cut();
    FitInput input = fit_input_from_layout(fit.fitted, *fitted_cut, &fit.patch_origin);
    add_time(fit, &FitStageSeconds::cut, t);
    return input;
  };
  if (fits_alike(previous, options, fit.quads)) {
    // Restored when the partial refit is not taken: a full fit starts from here.
    std::optional<std::tuple<PatchLayout, std::optional<CutLayout>, int>> start;
    if (fit.subdivisions < previous->subdivisions) start.emplace(fit.fitted, fitted_cut, fit.subdivisions);
    try {
      while (fit.subdivisions < previous->subdivisions) subdivide();
    } catch (const EditRefused&) {
    }
    if (fit.subdivisions == previous->subdivisions) {
      FitInput input = cut_stage();
      announce(options, "fit");
      const Stopwatch t;
      std::optional<PartialRefit> refit = refit_changed_patches(*previous, fitted_cut->mesh, input, fit_options);
      if (refit) {
        fit.subdivision_stopped = previous->subdivision_stopped;
        fit.cut = std::move(*fitted_cut);
        fit.input = std::move(input);
        fit.result = std::move(refit->result);
        fit.closest = std::move(refit->closest);
        fit.refitted = refit->refitted;
        fit.wall.fit += refit->fit_seconds;
        fit.wall.deviation += refit->deviation_seconds;
        fit.cpu.fit += t.cpu_seconds();  // the refit's deviation included
        const Stopwatch summary;
        summarize_deviation(fit, input_vertices);
        add_time(fit, &FitStageSeconds::deviation, summary);
        return;
      }
      add_time(fit, &FitStageSeconds::fit, t);
    }
    if (start) std::tie(fit.fitted, fitted_cut, fit.subdivisions) = std::move(*start);
  }

  const double absolute_tolerance = !fit_options.tolerance       ? 0.0
                                    : fit_options.absolute_tolerance ? *fit_options.tolerance
                                                                     : *fit_options.tolerance * bounding_box_diagonal(fit.quads.base());
  for (;;) {
    fit.input = cut_stage();
    announce(options, "fit");
    const Stopwatch t;
    const bool may_subdivide = fit_options.tolerance && fit.subdivisions < options.max_subdivisions && fit.subdivision_stopped.empty();
    fit.result = fit_patches(fitted_cut->mesh, fit.input, may_subdivide ? fixed_n : fit_options);
    add_time(fit, &FitStageSeconds::fit, t);
    if (!may_subdivide) break;
    if (fit.result.report.data_max_distance <= absolute_tolerance) {
      fit.result.report.tolerance = absolute_tolerance;
      fit.result.report.tolerance_met = true;
      break;
    }
    try {
      subdivide();  // the layout is unchanged when it is refused
    } catch (const EditRefused& e) {
      fit.subdivision_stopped = e.what();  // too coarse somewhere: raise n instead
    }
  }
  fit.cut = std::move(*fitted_cut);
  fit.refitted = fit.input.n_patches();

  announce(options, "deviation");
  const Stopwatch t;
  fit.closest = vertex_closest_points(fit.cut.mesh, fit.input, fit.result.network, deviation_projection(), fit_options.progress);
  summarize_deviation(fit, input_vertices);
  add_time(fit, &FitStageSeconds::deviation, t);
}

//! `options` without its callbacks, as a LayoutFit keeps them.
FitLayoutOptions without_callbacks(FitLayoutOptions options) {
  options.fit.progress = {};
  options.fit.cancel = nullptr;
  options.quadrangulate.prefer_merge_across = {};
  options.stage = {};
  return options;
}

}  // namespace

bool same_fit(const FitLayoutOptions& a, const FitLayoutOptions& b) {
  return fit_key(a.fit) == fit_key(b.fit) && quadrangulate_key(a.quadrangulate) == quadrangulate_key(b.quadrangulate) &&
         a.subdivide == b.subdivide && a.max_subdivisions == b.max_subdivisions;
}

std::vector<double> LayoutFit::vertex_distances() const {
  std::vector<double> d(deviation_vertices);
  for (std::size_t v = 0; v < d.size(); ++v) d[v] = closest[v].closest.distance;
  return d;
}

std::vector<Vec3> curve_positions(const PatchLayout& layout, CurveId curve) {
  std::vector<Vec3> points;
  for (const SurfacePoint& sp : layout.curve(curve).path) points.push_back(sp.position(layout.base()));
  const auto less = [](const Vec3& a, const Vec3& b) { return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z()); };
  if (std::lexicographical_compare(points.rbegin(), points.rend(), points.begin(), points.end(), less)) std::reverse(points.begin(), points.end());
  return points;
}

LayoutFit fit_layout(const PatchLayout& layout, const FitLayoutOptions& options, const LayoutFit* previous) {
  const Stopwatch start;
  LayoutFit fit;
  fit.options = without_callbacks(options);
  CutLayout cut = make_quads(fit, layout, options, previous, true);
  if (fits_alike(previous, options, fit.quads) && previous->quads_text == fit.quads_text) {
    LayoutFit reused = *previous;
    reused.refitted = 0;
    reused.wall = reused.cpu = {};
    reused.wall.total = start.wall_seconds();
    reused.cpu.total = start.cpu_seconds();
    return reused;
  }
  fit_quads(fit, std::move(cut), layout.base().n_vertices(), options, previous);
  fit.wall.total = start.wall_seconds();
  fit.cpu.total = start.cpu_seconds();
  return fit;
}

MeshFit fit_mesh(std::shared_ptr<const SurfaceMesh> mesh, const FitMeshOptions& options) {
  const Stopwatch start;
  MeshFit result;
  LayoutFit& fit = result.fit;
  fit.options = without_callbacks(options.fit);
  const auto announce_mesh = [&](std::string_view stage) {
    if (options.stage) options.stage(stage);
  };
  const std::size_t attempts = options.layout || options.edits ? 1 : options.segmentations.size();
  if (!options.layout && attempts == 0) throw InvalidInputError("fit_mesh: no segmentation to try");
  std::optional<CutLayout> cut;
  for (std::size_t i = 0; i < attempts; ++i) {
    try {
      PatchLayout layout;
      if (options.layout) {
        layout = *options.layout;
      } else {
        announce_mesh("segment");
        const Stopwatch t;
        SegmentedLayout segmented = segment_layout(mesh, options.segmentations[i]);
        result.tiles_seconds = segmented.tiles_seconds;
        result.layout_seconds = segmented.layout_seconds;
        result.segment_cpu_seconds += t.cpu_seconds();
        result.tiles = segmented.tiled.tiles.n_tiles();
        result.refinements = segmented.tiled.refined_because.size() + segmented.refined_because.size();
        result.boundary_fans_because = segmented.boundary_fans_because;
        result.working_split_edges = segmented.working_split_edges;
        result.working_because = segmented.working_because;
        layout = std::move(segmented.rough.layout);
      }
      if (options.edits) {
        announce_mesh("edits");
        const Stopwatch t;
        EditScriptOptions edit_options;
        edit_options.segment = options.segmentations.empty() ? SegmentLayoutOptions{} : options.segmentations.front();
        edit_options.segment.progress = {};  // an edit's segmentation is part of the edits stage
        apply_edit_script(layout, *options.edits, edit_options);
        result.edits_seconds = t.wall_seconds();
        result.edits_cpu_seconds = t.cpu_seconds();
      }
      result.corners = layout.n_alive_corners();
      result.working_vertices = layout.base().n_vertices();
      result.working_faces = layout.base().n_faces();
      fit.quadrangulation = {};
      cut = make_quads(fit, layout, options.fit, nullptr, false);
      result.segmentation = i;
      break;
    } catch (const TopologyError& e) {
      if (i + 1 == attempts) throw;
      result.fallbacks.push_back(e.what());
    }
  }
  fit_quads(fit, std::move(*cut), mesh->n_vertices(), options.fit, nullptr);
  fit.wall.total = start.wall_seconds();
  fit.cpu.total = start.cpu_seconds();
  return result;
}

}  // namespace meshfit
