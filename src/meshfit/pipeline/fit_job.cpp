#include "meshfit/pipeline/fit_job.h"

#include <sys/resource.h>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "meshfit/core/atomic_file.h"
#include "meshfit/core/stopwatch.h"
#include "meshfit/export/deviation_ply.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/mesh_hash.h"

namespace meshfit {

namespace {

std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

void check_range(const char* option, int value, IntRange range) {
  if (value < range.min || value > range.max)
    throw OptionError(std::string(option) + " " + std::to_string(value) + ": expected a whole number from " + std::to_string(range.min) +
                      " to " + std::to_string(range.max));
}

void check_range(const char* option, double value, double min, double max) {
  if (!(value >= min && value <= max))
    throw OptionError(std::string(option) + " " + number_text(value) + ": expected a number from " + number_text(min) + " to " +
                      number_text(max));
}

void check_positive(const char* option, const std::optional<double>& value) {
  if (value && !(*value > 0 && std::isfinite(*value)))
    throw OptionError(std::string(option) + " " + number_text(*value) + ": expected a positive number");
}

nlohmann::json quality_json(const QuadQuality& q) {
  return {{"quads", q.quads}, {"angle_min", q.angle_min}, {"angle_max", q.angle_max}, {"angle_median", q.angle_median},
          {"side_ratio_max", q.ratio_max}, {"side_ratio_median", q.ratio_median}};
}

//! The report's continuity: the totals, and per used curve id its class and normal jumps (degrees).
nlohmann::json continuity_json(const ContinuityReport& c) {
  nlohmann::json curves = nlohmann::json::array();
  for (std::size_t id = 0; id < c.curves.size(); ++id) {
    const CurveContinuity& cc = c.curves[id];
    if (!cc.shared) continue;
    curves.push_back({{"curve", id}, {"kind", cc.crease ? "crease" : "smooth"}, {"dihedral", cc.dihedral},
                      {"max_jump", cc.max_jump}, {"median_jump", cc.median_jump}});
  }
  return {{"mode", continuity_name(c.continuity)}, {"crease_angle", c.crease_angle}, {"smooth_curves", c.smooth_curves},
          {"crease_curves", c.crease_curves}, {"g1_curves", c.g1_curves}, {"smooth_samples", c.smooth_samples},
          {"smooth_median", c.smooth_median}, {"smooth_p95", c.smooth_p95}, {"smooth_max", c.smooth_max},
          {"crease_max_difference", c.crease_max_difference},
          {"smooth_max_curve", c.smooth_curves ? nlohmann::json(c.smooth_max_curve) : nlohmann::json()},
          {"smooth_max_point", c.smooth_curves ? nlohmann::json{c.smooth_max_point.x(), c.smooth_max_point.y(), c.smooth_max_point.z()} : nlohmann::json()},
          {"curves", curves}};
}

}  // namespace

void SegmentationSettings::check() const {
  check_positive("--corner-tolerance", corner_tolerance);
  if (max_refinements < 0) throw OptionError("--max-refinements " + std::to_string(max_refinements) + ": expected a number >= 0");
  if (disk_test != DiskTest::exact && disk_test != DiskTest::paper) throw OptionError("--disk-test: expected exact or paper");
}

SegmentLayoutOptions SegmentationSettings::options() const {
  // Out-of-range values are bad input (exit 3), said before any work.
  const double size = patch_size.value_or(has_corners() ? 0.0 : default_patch_size);
  const double angle = crease_angle.value_or(has_corners() ? 0.0 : default_crease_angle);
  if (!(size >= 0 && size <= 10))
    throw OptionError("--patch-size " + number_text(size) + ": expected a fraction of the diagonal in [0, 10] (0: off)");
  if (!(min_patch_faces >= 0 && min_patch_faces <= 1e9))
    throw OptionError("--min-patch-faces " + number_text(min_patch_faces) + ": expected a number of faces >= 0 (0: no limit)");
  if (!(working_edge >= 0 && working_edge <= 1e6))
    throw OptionError("--working-edge " + number_text(working_edge) + ": expected a fraction of the patch size >= 0 (0: off)");
  if (!(angle == 0 || (angle > 0 && angle < 180)))
    throw OptionError("--crease-angle " + number_text(angle) + ": expected degrees in (0, 180), or 0 for off");
  SegmentLayoutOptions o;
  o.tiles.tiles.seed = seed;
  o.tiles.tiles.disk_test = disk_test;
  o.tiles.tiles.max_tile_radius = size;
  o.tiles.tiles.crease_angle = angle;
  o.tiles.tiles.min_tile_faces = min_patch_faces;
  o.tiles.max_refinements = max_refinements;
  o.tiles.snap.tolerance = corner_tolerance;
  if (corner_points) o.tiles.corners = *corner_points;
  else if (!corners.empty()) o.tiles.corners = read_corner_points(corners);  // IoError (exit 3) for a missing file
  o.layout.smooth = !no_smooth;
  o.max_layout_refinements = max_refinements;
  o.working_edge = working_edge;
  return o;
}

QuadrangulateOptions SegmentationSettings::quadrangulate_options() const {
  QuadrangulateOptions o;
  o.walk_triangles = !no_walk;
  o.crease_angle = fit_crease_angle();
  return o;
}

std::vector<SegmentLayoutOptions> SegmentationSettings::fallbacks(const SegmentLayoutOptions& first) const {
  std::vector<SegmentLayoutOptions> result;
  SegmentLayoutOptions o = first;
  if (!crease_angle && o.tiles.tiles.crease_angle > 0) {
    o.tiles.tiles.crease_angle = 0;
    result.push_back(o);
  }
  if (!patch_size && o.tiles.tiles.max_tile_radius > 0) {
    o.tiles.tiles.max_tile_radius = 0;
    result.push_back(o);
  }
  return result;
}

void check_fit_settings(const FitSettings& s) {
  s.segmentation.check();
  if (s.control_points) check_range("--control-points", *s.control_points, FitSettings::control_points_range);
  check_positive("--tolerance", s.tolerance);
  if (s.absolute && !s.tolerance) throw OptionError("--absolute requires --tolerance");
  if (s.refinement != Refinement::uniform && s.refinement != Refinement::strips) throw OptionError("--refine: expected uniform or strips");
  check_range("--max-control-points", s.max_control_points, FitSettings::control_points_range);
  check_range("--subdivide", s.subdivide, FitSettings::subdivide_range);
  check_range("--max-subdivisions", s.max_subdivisions, FitSettings::subdivide_range);
  if (s.parametrization != Parametrization::coons && s.parametrization != Parametrization::harmonic &&
      s.parametrization != Parametrization::automatic)
    throw OptionError("--parametrization: expected coons, harmonic or auto");
  check_range("--smoothing", s.smoothing, 0.0, FitOptions::max_smoothing);
  check_range("--fairness-rounds", s.fairness_rounds, FitSettings::fairness_rounds_range);
  check_range("--corrections", s.corrections, FitSettings::corrections_range);
  check_range("--min-improvement", s.min_improvement, 0.0, 1.0);
  check_range("--relaxation", s.relaxation, FitSettings::min_relaxation, FitSettings::max_relaxation);
  check_range("--degree", s.degree, FitSettings::degree_range);
  if (s.continuity != Continuity::g1 && s.continuity != Continuity::c0) throw OptionError("--continuity: expected g1 or c0");
  if (!(s.g1_weight > 0 && std::isfinite(s.g1_weight)))
    throw OptionError("--g1-weight " + number_text(s.g1_weight) + ": expected a positive number");
  if (s.threads < 0) throw OptionError("--threads " + std::to_string(s.threads) + ": expected a number >= 0");
  check_positive("--deviation-scale", s.deviation_scale);
  check_range("--obj-resolution", s.obj_resolution, FitSettings::obj_resolution_range);
}

FitJob prepare_fit_job(const FitSettings& s) {
  FitJob job;
  job.outputs.assign(s.outputs.begin(), s.outputs.end());
  for (const auto& o : job.outputs) export_format(o);  // InvalidInputError for an unknown extension
  job.export_options.cad.units = parse_length_unit(s.units);
  job.export_options.obj_resolution = s.obj_resolution;
  FitMeshOptions& options = job.options;
  if (!s.edits.empty()) options.edits = read_edit_script(s.edits);
  FitOptions& fit_options = options.fit.fit;
  fit_options.control_points = s.control_points ? *s.control_points : std::max(fit_options.control_points, s.degree + 1);
  fit_options.tolerance = s.tolerance;
  fit_options.absolute_tolerance = s.absolute;
  fit_options.refinement = s.refinement;
  fit_options.max_control_points = s.max_control_points;
  fit_options.parametrization = s.parametrization;
  fit_options.smoothing = s.smoothing;
  fit_options.fairness_rounds = s.fairness_rounds;
  fit_options.degree = s.degree;
  fit_options.max_corrections = s.corrections;
  fit_options.min_improvement = s.min_improvement;
  fit_options.relaxation = s.relaxation;
  fit_options.continuity = s.continuity;
  fit_options.g1_weight = s.g1_weight;
  // Creases of the continuity: the segmentation's crease angle when it is on, else the default one.
  fit_options.crease_angle = s.segmentation.fit_crease_angle();
  options.fit.quadrangulate = s.segmentation.quadrangulate_options();
  options.fit.subdivide = s.subdivide;
  options.fit.max_subdivisions = s.max_subdivisions;
  return job;
}

FitJobResult run_fit_job(FitJob job, std::shared_ptr<const LoadedMesh> mesh, const FitSettings& s, const FitJobCallbacks& callbacks) {
  const Stopwatch start;
  // The threads: an arena of FitSettings::threads, more than the cores if asked (the global limit
  // is raised with it), so that results can be checked not to depend on it.
  std::optional<tbb::global_control> threads;
  if (s.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(s.threads));
  tbb::task_arena arena(s.threads > 0 ? s.threads : tbb::task_arena::automatic);
  const auto stage = [&callbacks](std::string_view name) {
    if (callbacks.stage) callbacks.stage(name);
  };
  const LoadedMesh& loaded = *mesh;
  nlohmann::json wall = nlohmann::json::object(), cpu = nlohmann::json::object();
  wall["read"] = loaded.read_seconds;
  wall["build"] = loaded.build_seconds;
  cpu["read"] = loaded.read_cpu_seconds;
  cpu["build"] = loaded.build_cpu_seconds;
  // The mesh, owned by `mesh`: every layout of the fit holds it.
  const std::shared_ptr<const SurfaceMesh> input(mesh, &loaded.build.mesh);
  FitJobResult result;
  Stopwatch t;
  result.info = compute_mesh_info(*input);
  wall["info"] = t.wall_seconds();
  cpu["info"] = t.cpu_seconds();
  ExportOptions& export_options = job.export_options;
  export_options.cad.product_name = !s.product.empty() ? s.product : std::filesystem::path(loaded.source).stem().string();

  // 2. The layout: segmented (paper 2.1-2.3; without an edit script, again without the default
  // crease / size corners when it cannot be built or made all quads with them) or loaded.
  FitMeshOptions& options = job.options;
  const SegmentLayoutOptions segment_options = s.segmentation.options();
  options.segmentations = {segment_options};
  for (SegmentLayoutOptions& o : s.segmentation.fallbacks(segment_options)) options.segmentations.push_back(std::move(o));
  if (callbacks.fraction)
    for (SegmentLayoutOptions& o : options.segmentations) o.progress = callbacks.fraction;
  if (!s.layout.empty()) {
    stage("layout");
    t = {};
    options.layout = load_layout_for(s.layout, input, segment_options);  // on the input or its working mesh
    wall["layout"] = t.wall_seconds();
    cpu["layout"] = t.cpu_seconds();
  }
  const bool segmented = !options.layout;

  // 3-6. The edits (paper 2.4), quads only, cut and fit (paper 3; with a tolerance, the layout is
  // first subdivided up to max_subdivisions times with n fixed, then n is raised), deviation.
  options.fit.fit.progress = callbacks.fraction;
  options.fit.stage = callbacks.stage;
  options.stage = callbacks.stage;
  result.fit = arena.execute([&] { return fit_mesh(input, options); });
  const MeshFit& mesh_fit = result.fit;
  const LayoutFit& fit = mesh_fit.fit;
  if (segmented) {
    result.segmentation = options.segmentations[mesh_fit.segmentation];
    result.segmentation.progress = {};
    wall["tiles"] = mesh_fit.tiles_seconds;  // the CPU time is the sum, "segment"
    wall["layout"] = mesh_fit.layout_seconds;
    cpu["segment"] = mesh_fit.segment_cpu_seconds;
  }
  if (options.edits) {
    wall["edits"] = mesh_fit.edits_seconds;
    cpu["edits"] = mesh_fit.edits_cpu_seconds;
  }
  for (const auto& [name, part] : {std::pair{"quadrangulate", &FitStageSeconds::quadrangulate}, {"subdivide", &FitStageSeconds::subdivide},
                                   {"cut", &FitStageSeconds::cut}, {"fit", &FitStageSeconds::fit}, {"deviation", &FitStageSeconds::deviation}}) {
    wall[name] = fit.wall.*part;
    cpu[name] = fit.cpu.*part;
  }
  const FitReport& fr = fit.result.report;
  const MaxRms& dev = fit.deviation;

  // 7. Outputs: the shape is built and checked once, each file is written whole or not at all.
  stage("export");
  t = {};
  if (callbacks.fraction) export_options.progress = callbacks.fraction;
  if (!job.outputs.empty()) result.shape = export_network(job.outputs, fit.result.network, fit.input.patch_sides, export_options);
  export_options.progress = {};
  if (!s.deviation.empty()) {
    const double scale = s.deviation_scale ? *s.deviation_scale : fr.tolerance ? *fr.tolerance : std::max(dev.max, 1e-300);
    write_deviation_ply(s.deviation, *input, fit.vertex_distances(), scale);
  }
  wall["export"] = t.wall_seconds();
  cpu["export"] = t.cpu_seconds();
  wall["total"] = start.wall_seconds() + loaded.read_seconds + loaded.build_seconds;
  cpu["total"] = start.cpu_seconds() + loaded.read_cpu_seconds + loaded.build_cpu_seconds;
  result.export_options = export_options;

  const MeshInfo& info = result.info;
  const double diagonal = info.diagonal;
  auto relative = [&](double d) { return diagonal > 0 ? d / diagonal : 0.0; };
  nlohmann::json& j = result.report;
  j["input"] = loaded.source;
  j["mesh_hash"] = mesh_hash(*input);
  j["faces"] = input->n_faces();
  j["vertices"] = input->n_vertices();
  j["components"] = info.components.size();
  std::size_t genus = 0;
  for (const auto& c : info.components) genus += c.genus;
  j["genus"] = genus;
  j["boundary_loops"] = info.boundary_loops;
  j["diagonal"] = diagonal;
  j["tiles"] = mesh_fit.tiles;
  j["refinements"] = mesh_fit.refinements;
  j["boundary_fans"] = {{"used", !mesh_fit.boundary_fans_because.empty()}, {"because", mesh_fit.boundary_fans_because}};
  j["working_mesh"] = {{"vertices", mesh_fit.working_vertices}, {"faces", mesh_fit.working_faces}, {"split_edges", mesh_fit.working_split_edges},
                       {"because", mesh_fit.working_because}};
  j["corners"] = fit.fitted.n_alive_corners();
  j["corners_before_quadrangulation"] = mesh_fit.corners;
  j["patches"] = fit.input.n_patches();
  j["quadrangulation"] = quadrangulate_json(fit.quadrangulation);
  j["segmentation_fallbacks"] = mesh_fit.fallbacks;
  j["subdivisions"] = fit.subdivisions;
  if (!fit.subdivision_stopped.empty()) j["subdivision_stopped"] = fit.subdivision_stopped;
  j["control_points"] = fr.control_points;
  j["refinement"] = refinement_name(fit.options.fit.refinement);
  j["uniform_control_points"] = fr.uniform;
  j["strips"] = fr.strips;
  j["total_control_points"] = fr.n_unknowns;
  j["degree"] = fr.degree;
  j["parametrization"] = parametrization_name(fr.parametrization);
  j["corrections"] = fr.corrections;
  j["fairness"] = {{"rounds", fr.fairness.rounds}, {"kept", fr.fairness.kept}, {"raised_patches", fr.fairness.raised_patches}};
  j["relaxation"] = fr.relaxation;
  j["relaxation_retries"] = fr.relaxation_retries;
  j["tried_control_points"] = fr.tried_control_points;
  j["rms_history"] = fr.rms_history;
  j["tolerance"] = fr.tolerance ? nlohmann::json(*fr.tolerance) : nlohmann::json(nullptr);
  j["tolerance_met"] = fr.tolerance_met;
  j["c0_gap"] = fr.c0_gap;
  j["continuity"] = continuity_json(fr.continuity);
  j["flipped_faces"] = fr.flipped_faces;
  j["fit_points"] = {{"count", fr.n_points}, {"max", fr.max_distance}, {"rms", fr.rms_distance},
                     {"max_relative", fr.max_relative()}, {"rms_relative", fr.rms_relative()}};
  j["deviation"] = {{"vertices", fit.deviation_vertices}, {"max", dev.max}, {"rms", dev.rms},
                    {"max_relative", relative(dev.max)}, {"rms_relative", relative(dev.rms)}};
  const SurfaceToMesh& s2m = fit.surface_to_mesh;
  j["surface_to_mesh"] = {{"samples", s2m.samples}, {"max", s2m.max}, {"rms", s2m.rms}, {"max_relative", relative(s2m.max)},
                          {"rms_relative", relative(s2m.rms)}, {"worst_patch", s2m.worst_patch},
                          {"worst_point", {s2m.worst_point.x(), s2m.worst_point.y(), s2m.worst_point.z()}}};
  nlohmann::json per_patch = nlohmann::json::array();
  for (std::size_t i = 0; i < fr.patches.size(); ++i) {
    const auto& p = fr.patches[i];
    per_patch.push_back({{"points", p.n_points}, {"max", p.max_distance}, {"rms", p.rms_distance}, {"flipped_faces", p.flipped_faces},
                         {"surface_to_mesh_max", i < s2m.patch_max.size() ? s2m.patch_max[i] : 0.0}, {"fairness_scale", p.fairness_scale}});
  }
  j["per_patch"] = per_patch;
  if (result.shape) j["shape"] = shape_json(*result.shape);
  j["outputs"] = s.outputs;
  if (!s.deviation.empty()) j["deviation_ply"] = s.deviation;
  j["problems"] = problems_json(loaded.build);
  j["seconds"] = wall;
  j["fit_seconds"] = {{"parametrization", fr.seconds.parametrization}, {"assembly", fr.seconds.assembly},
                      {"solve", fr.seconds.solve}, {"projection", fr.seconds.projection}, {"total", fr.seconds.total}};
  j["cpu_seconds"] = cpu;
  j["peak_rss_bytes"] = peak_rss_bytes();
  if (!s.report.empty()) write_json_file(s.report, j);
  return result;
}

nlohmann::json quadrangulate_json(const QuadrangulateReport& r) {
  return {{"triangles_before", r.triangles_before}, {"quads_before", r.quads_before}, {"pairs_merged", r.pairs_merged},
          {"triangles_walked", r.triangles_walked}, {"triangles_to_boundary", r.triangles_to_boundary}, {"quads_walked", r.quads_walked}, {"triangles_split", r.triangles_split}, {"doublet_corners", r.doublet_corners},
          {"corners_kept_in_three", r.corners_kept_in_three}, {"doublets_merged", r.doublets_merged},
          {"quads_split_two", r.quads_split_two}, {"quads_split_four", r.quads_split_four}, {"quads_after", r.quads_after},
          {"smoothed", r.smoothed}, {"embedded_patches", r.embedded_patches}, {"quality_before", quality_json(r.before)},
          {"quality_after", quality_json(r.after)}};
}

nlohmann::json problems_json(const BuildResult& build) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : build.problems) {
    const char* action = p.action == ProblemAction::refused ? "refused" : p.action == ProblemAction::repaired ? "repaired" : "noted";
    a.push_back({{"kind", problem_name(p.kind)}, {"action", action}, {"count", p.count}, {"first", p.first_faces}, {"message", p.message}});
  }
  return a;
}

nlohmann::json shape_json(const ShapeSummary& s) {
  return {{"faces", s.faces},           {"shells", s.shells},
          {"closed_shells", s.closed_shells}, {"solids", s.solids},
          {"volume", s.volume},         {"free_edges", s.free_edges},
          {"free_edge_loops", s.free_edge_loops}, {"valid", s.valid}};
}

void write_json_file(const std::string& path, const nlohmann::json& j) { write_file_atomically(path, j.dump(2) + "\n"); }

std::size_t peak_rss_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;  // Linux reports kilobytes
}

}  // namespace meshfit
