// meshfit fit INPUT -o OUT... : the whole job. Read and check the mesh, segment it (or load a
// layout), apply an edit script, make every patch a quad, fit the B-spline network and write it
// (STEP, IGES, OBJ, JSON), with a deviation picture and a JSON report.

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cli_common.h"
#include "progress.h"
#include "meshfit/core/error.h"
#include "meshfit/export/deviation.h"
#include "meshfit/export/export_network.h"
#include "meshfit/fit/fit_input.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/mesh_hash.h"
#include "meshfit/mesh/mesh_info.h"
#include "meshfit/spline/knot_vector.h"

namespace meshfit::cli {
namespace {

struct FitArgs {
  InputOptions input;
  SegmentationArgs segmentation;
  std::string layout;  // --layout: use this layout instead of segmenting
  std::string edits;
  std::optional<int> control_points;
  std::optional<double> tolerance;
  bool absolute = false;
  Parametrization parametrization = FitOptions{}.parametrization;
  double smoothing = FitOptions{}.smoothing;
  int max_control_points = FitOptions{}.max_control_points;
  int degree = FitOptions{}.degree;
  int corrections = FitOptions{}.max_corrections;
  double min_improvement = FitOptions{}.min_improvement;
  double relaxation = FitOptions{}.relaxation;
  int threads = 0;
  std::vector<std::string> outputs;
  std::string deviation;
  std::optional<double> deviation_scale;
  std::string units = "mm";
  std::string product;
  int obj_resolution = ExportOptions{}.obj_resolution;
  int subdivide = 0;
  int max_subdivisions = 2;
  std::string report;
  ProgressArgs progress;
};

// Wall time and process CPU time (all threads: std::clock) of the report's stages. On a shared
// machine the wall times grow with the load, the CPU times much less.
struct Stopwatch {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
  double wall_seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count(); }
  double cpu_seconds() const { return static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC; }
};

struct StageTimes {
  nlohmann::json wall = nlohmann::json::object(), cpu = nlohmann::json::object();
  //! Adds the time since `since` to the stage (stages met twice, such as cut and fit, add up).
  void add(const std::string& stage, const Stopwatch& since) {
    wall[stage] = wall.value(stage, 0.0) + since.wall_seconds();
    cpu[stage] = cpu.value(stage, 0.0) + since.cpu_seconds();
  }
};


nlohmann::json shape_json(const ShapeSummary& s) {
  return {{"faces", s.faces},           {"shells", s.shells},
          {"closed_shells", s.closed_shells}, {"solids", s.solids},
          {"volume", s.volume},         {"free_edges", s.free_edges},
          {"free_edge_loops", s.free_edge_loops}, {"valid", s.valid}};
}

struct Stats {
  double max = 0, rms = 0;
};
Stats stats(const std::vector<double>& d, std::size_t n) {
  Stats s;
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    s.max = std::max(s.max, d[i]);
    sum += d[i] * d[i];
  }
  s.rms = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  return s;
}

//! TBB sets itself up on first use (its scheduler, its allocator library, the worker threads, the
//! calling thread's arena): 2.2-3.2 ms on this project's VMs, which the fit, the first stage to use
//! it, paid. A thread of its own sets up `arena` (in which the stages that use TBB then run) while
//! the mesh is read and segmented (one core's work); joined when the result is destroyed. None
//! when no thread can be started (the arena then sets itself up in the fit).
std::jthread start_tbb(tbb::task_arena& arena) noexcept {
  try {
    return std::jthread([&arena] { arena.execute([] { tbb::parallel_for(0, tbb::this_task_arena::max_concurrency(), [](int) {}); }); });
  } catch (const std::exception&) {  // std::system_error, std::bad_alloc
    return {};
  }
}

int run_fit(const FitArgs& args) {
  const Stopwatch start;
  std::optional<tbb::global_control> threads;
  if (args.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(args.threads));
  tbb::task_arena arena;
  const std::jthread tbb_start = start_tbb(arena);
  Progress progress(args.progress.quiet, args.progress.force);
  const auto report_fraction = [&progress](double f) { progress.fraction(f); };
  StageTimes seconds;

  // 0. Everything that can be checked before the work: output extensions, the unit, the scripts.
  std::vector<std::filesystem::path> outputs(args.outputs.begin(), args.outputs.end());
  for (const auto& o : outputs) export_format(o);  // InvalidInputError for an unknown extension
  ExportOptions export_options;
  export_options.cad.units = parse_length_unit(args.units);
  export_options.obj_resolution = args.obj_resolution;
  std::optional<EditScript> script;
  if (!args.edits.empty()) script = read_edit_script(args.edits);

  // 1. Read and check the mesh.
  progress.stage("read");
  const LoadedMesh loaded = load_mesh_or_throw(args.input.input, args.input.load_options());
  seconds.wall["read"] = loaded.read_seconds;
  seconds.wall["build"] = loaded.build_seconds;
  seconds.cpu["read"] = loaded.read_cpu_seconds;
  seconds.cpu["build"] = loaded.build_cpu_seconds;
  const std::shared_ptr<const SurfaceMesh> input(std::shared_ptr<const SurfaceMesh>(), &loaded.build.mesh);
  Stopwatch t0;
  const MeshInfo info = compute_mesh_info(*input);
  seconds.add("info", t0);
  if (!args.product.empty()) export_options.cad.product_name = args.product;
  else export_options.cad.product_name = std::filesystem::path(loaded.source).stem().string();

  // 2. The layout: segmented (tiles, their dual, smoothing: paper 2.1-2.3) or loaded.
  SegmentLayoutOptions segment_options = args.segmentation.options();
  PatchLayout layout;
  std::size_t tiles = 0, refinements = 0;
  std::optional<QuadrangulateReport> quadrangulated;
  std::optional<CutLayout> cut_layout;  // the quad layout's cut, handed back by the edit that made it
  std::vector<std::string> fallbacks;  // why the default crease or size corners were given up, if they were
  if (args.layout.empty()) {
    // Without an edit script (whose ids belong to one layout), a layout that cannot be built or
    // made all-quad with the default crease / size corners is tried again without them.
    std::vector<SegmentLayoutOptions> attempts = {segment_options};
    if (!script)
      for (SegmentLayoutOptions& o : args.segmentation.fallbacks(segment_options)) attempts.push_back(std::move(o));
    for (std::size_t i = 0; i < attempts.size(); ++i) {
      try {
        progress.stage("segment");
        t0 = {};
        if (progress.enabled()) attempts[i].progress = report_fraction;
        SegmentedLayout segmented = segment_layout(input, attempts[i]);
        attempts[i].progress = {};
        seconds.wall["tiles"] = segmented.tiles_seconds;  // the CPU time is the sum, "segment"
        seconds.wall["layout"] = segmented.layout_seconds;
        seconds.cpu["segment"] = t0.cpu_seconds();
        tiles = segmented.tiled.tiles.n_tiles();
        refinements = segmented.tiled.refined_because.size() + segmented.refined_because.size();
        layout = std::move(segmented.rough.layout);
        if (attempts.size() > 1) {
          progress.stage("quadrangulate");
          t0 = {};
          quadrangulated = quadrangulate(layout, args.segmentation.quadrangulate_options(), &cut_layout);
          seconds.add("quadrangulate", t0);
        }
        segment_options = attempts[i];
        break;
      } catch (const TopologyError& e) {
        if (i + 1 == attempts.size()) throw;
        fallbacks.push_back(e.what());
      }
    }
  } else {
    progress.stage("layout");
    t0 = {};
    layout = load_layout(args.layout, input);
    seconds.add("layout", t0);
  }
  const std::size_t corners = layout.n_alive_corners();

  // 3. The user's edits (paper 2.4), replayed in order; all or nothing.
  if (script) {
    progress.stage("edits");
    t0 = {};
    EditScriptOptions edit_options;
    edit_options.segment = segment_options;
    apply_edit_script(layout, *script, edit_options);
    seconds.add("edits", t0);
  }

  // 4. Quads only. The cut mesh made to validate the result is the one the fit needs.
  if (!quadrangulated) {
    progress.stage("quadrangulate");
    t0 = {};
    quadrangulated = quadrangulate(layout, args.segmentation.quadrangulate_options(), &cut_layout);
    seconds.add("quadrangulate", t0);
  }
  const QuadrangulateReport& quads = *quadrangulated;

  // 5. Cut and fit (paper 3). With a tolerance, the layout is first subdivided (every quad into
  // four) up to --max-subdivisions times with n fixed, then n is raised.
  FitOptions fit_options;
  // Without --control-points, the default n or degree + 1 when higher (the fewest a degree allows).
  fit_options.control_points = args.control_points ? *args.control_points : std::max(fit_options.control_points, args.degree + 1);
  fit_options.tolerance = args.tolerance;
  fit_options.absolute_tolerance = args.absolute;
  fit_options.max_control_points = args.max_control_points;
  fit_options.parametrization = args.parametrization;
  fit_options.smoothing = args.smoothing;
  fit_options.degree = args.degree;
  fit_options.max_corrections = args.corrections;
  fit_options.min_improvement = args.min_improvement;
  fit_options.relaxation = args.relaxation;
  fit_options.progress = report_fraction;
  FitOptions fixed_n = fit_options;
  fixed_n.tolerance.reset();
  const double absolute_tolerance = !args.tolerance ? 0.0 : args.absolute ? *args.tolerance : *args.tolerance * info.diagonal;
  int subdivisions = 0;
  seconds.wall["subdivide"] = seconds.cpu["subdivide"] = 0.0;
  auto subdivide = [&] {
    progress.stage("subdivide");
    const Stopwatch t;
    subdivide_layout(layout, {}, &cut_layout);  // the new layout's cut; both unchanged when refused
    ++subdivisions;
    seconds.add("subdivide", t);
  };
  for (int i = 0; i < args.subdivide; ++i) subdivide();
  std::optional<FitInput> input_of_fit;
  std::optional<FitResult> result;
  std::string subdivision_stopped;  // why automatic subdivision gave up, if it did
  for (;;) {
    progress.stage("cut");
    Stopwatch t;
    if (!cut_layout) cut_layout = layout.cut();
    input_of_fit = fit_input_from_layout(layout, *cut_layout);
    seconds.add("cut", t);
    progress.stage("fit");
    t = {};
    const bool may_subdivide = args.tolerance && subdivisions < args.max_subdivisions && subdivision_stopped.empty();
    result = arena.execute([&] { return fit_patches(cut_layout->mesh, *input_of_fit, may_subdivide ? fixed_n : fit_options); });
    seconds.add("fit", t);
    if (!may_subdivide) break;
    if (result->report.max_distance <= absolute_tolerance) {
      result->report.tolerance = absolute_tolerance;
      result->report.tolerance_met = true;
      break;
    }
    try {
      subdivide();  // the layout is unchanged when it is refused
    } catch (const EditRefused& e) {
      subdivision_stopped = e.what();  // too coarse somewhere: raise n instead
    }
  }
  const CutLayout& cut = *cut_layout;
  const FitInput& fit_input = *input_of_fit;
  const FitResult& fitted = *result;
  const FitReport& fr = fitted.report;

  // 6. Deviation of the input's vertices (the cut mesh keeps them first, with their indices).
  progress.stage("deviation");
  t0 = {};
  const std::vector<double> distances =
      arena.execute([&] { return vertex_deviation(cut.mesh, fit_input, fitted.network, deviation_projection(), report_fraction); });
  const std::size_t n_input = input->n_vertices();
  const Stats dev = stats(distances, n_input);
  seconds.add("deviation", t0);

  // 7. Outputs: the shape is built and checked once, each file is written whole or not at all.
  progress.stage("export");
  t0 = {};
  std::optional<ShapeSummary> shape;
  if (progress.enabled()) export_options.progress = report_fraction;
  if (!outputs.empty()) shape = export_network(outputs, fitted.network, fit_input.patch_sides, export_options);
  if (!args.deviation.empty()) {
    const double scale = args.deviation_scale ? *args.deviation_scale : fr.tolerance ? *fr.tolerance : std::max(dev.max, 1e-300);
    write_deviation_ply(args.deviation, *input, std::vector<double>(distances.begin(), distances.begin() + n_input), scale);
  }
  seconds.add("export", t0);
  progress.done();
  seconds.add("total", start);

  const double diagonal = info.diagonal;
  auto relative = [&](double d) { return diagonal > 0 ? d / diagonal : 0.0; };
  if (!args.report.empty()) {
    nlohmann::json j;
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
    j["tiles"] = tiles;
    j["refinements"] = refinements;
    j["corners"] = layout.n_alive_corners();
    j["corners_before_quadrangulation"] = corners;
    j["patches"] = fit_input.n_patches();
    j["quadrangulation"] = quadrangulate_json(quads);
    j["segmentation_fallbacks"] = fallbacks;
    j["subdivisions"] = subdivisions;
    if (!subdivision_stopped.empty()) j["subdivision_stopped"] = subdivision_stopped;
    j["control_points"] = fr.control_points;
    j["degree"] = fr.degree;
    j["parametrization"] = parametrization_name(fr.parametrization);
    j["corrections"] = fr.corrections;
    j["relaxation"] = fr.relaxation;
    j["relaxation_retries"] = fr.relaxation_retries;
    j["tried_control_points"] = fr.tried_control_points;
    j["rms_history"] = fr.rms_history;
    j["tolerance"] = fr.tolerance ? nlohmann::json(*fr.tolerance) : nlohmann::json(nullptr);
    j["tolerance_met"] = fr.tolerance_met;
    j["c0_gap"] = fr.c0_gap;
    j["flipped_faces"] = fr.flipped_faces;
    j["fit_points"] = {{"count", fr.n_points}, {"max", fr.max_distance}, {"rms", fr.rms_distance},
                       {"max_relative", fr.max_relative()}, {"rms_relative", fr.rms_relative()}};
    j["deviation"] = {{"vertices", n_input}, {"max", dev.max}, {"rms", dev.rms},
                      {"max_relative", relative(dev.max)}, {"rms_relative", relative(dev.rms)}};
    nlohmann::json per_patch = nlohmann::json::array();
    for (const auto& p : fr.patches)
      per_patch.push_back({{"points", p.n_points}, {"max", p.max_distance}, {"rms", p.rms_distance}, {"flipped_faces", p.flipped_faces}});
    j["per_patch"] = per_patch;
    if (shape) j["shape"] = shape_json(*shape);
    j["outputs"] = args.outputs;
    if (!args.deviation.empty()) j["deviation_ply"] = args.deviation;
    j["problems"] = problems_json(loaded.build);
    j["seconds"] = seconds.wall;
    j["fit_seconds"] = {{"parametrization", fr.seconds.parametrization}, {"assembly", fr.seconds.assembly},
                        {"solve", fr.seconds.solve}, {"projection", fr.seconds.projection}, {"total", fr.seconds.total}};
    j["cpu_seconds"] = seconds.cpu;
    j["peak_rss_bytes"] = peak_rss_bytes();
    write_json_file(args.report, j);
  }

  if (!args.progress.quiet) {
    std::cout << "mesh: " << input->n_faces() << " faces, " << info.components.size() << " components, diagonal " << diagonal << "\n";
    std::cout << "patches: " << fit_input.n_patches() << " quads (" << quads.triangles_before << " triangles merged or split";
    if (subdivisions) std::cout << ", subdivided " << subdivisions << " times";
    std::cout << "), " << layout.n_alive_corners() << " corners\n";
    std::cout << "fit: " << fr.control_points << "x" << fr.control_points << " control points per patch, degree " << fr.degree << ", "
              << parametrization_name(fr.parametrization) << " parameters, " << fr.corrections << " corrections\n";
    std::cout << "deviation: max " << dev.max << " (" << relative(dev.max) << " of the diagonal), rms " << dev.rms << " ("
              << relative(dev.rms) << ")\n";
    if (fr.tolerance)
      std::cout << "tolerance: " << *fr.tolerance << (fr.tolerance_met ? " met" : " NOT met (raise --max-control-points)") << "\n";
    std::cout << "C0 gap between neighbouring patches: " << fr.c0_gap << "\n";
    if (shape)
      std::cout << "shape: " << shape->faces << " faces, " << shape->shells << " shells (" << shape->closed_shells << " closed), "
                << shape->solids << " solids, " << shape->free_edges << " free edges\n";
    for (const auto& o : args.outputs) std::cout << "written: " << o << "\n";
    if (!args.deviation.empty()) std::cout << "written: " << args.deviation << "\n";
    std::cout << "time: " << seconds.wall["total"].get<double>() << " s\n";
  }
  if (!fallbacks.empty() && !args.progress.quiet)
    std::cerr << "meshfit: note: segmented again with --crease-angle " << segment_options.tiles.tiles.crease_angle << " --patch-size "
              << segment_options.tiles.tiles.max_tile_radius << " (" << fallbacks.back() << ")\n";
  if (!subdivision_stopped.empty() && !args.progress.quiet)
    std::cerr << "meshfit: note: the layout could not be subdivided further (" << subdivision_stopped << "); raised n instead\n";
  if (!fr.tolerance_met)
    std::cerr << "meshfit: warning: the tolerance " << *fr.tolerance << " was not met with up to " << args.max_control_points
              << " control points per side (max deviation " << fr.max_distance << "); raise --max-control-points or segment finer\n";
  return 0;
}

}  // namespace

Command add_fit_command(CLI::App& parent) {
  auto args = std::make_shared<FitArgs>();
  CLI::App* app = parent.add_subcommand("fit", "Fit a network of B-spline patches (cubic unless --degree) to a mesh and write it as STEP, IGES, OBJ or JSON");
  args->input.add_to(*app);
  args->segmentation.add_to(*app);
  app->add_option("--layout", args->layout, "use this patch layout (meshfit-layout/1, from `meshfit segment -o` or `meshfit edit`) instead of segmenting");
  app->add_option("--edits", args->edits, "edit script (meshfit-edits/1) applied to the layout before fitting");
  app->add_option("--control-points", args->control_points, "control points per patch side (the same for every patch; with --tolerance, the first tried)")
                ->check(CLI::Range(4, 200));
  auto* t = app->add_option("--tolerance", args->tolerance,
                            "largest allowed vertex deviation, relative to the bounding-box diagonal unless --absolute; "
                            "raises the control points until it is met")
                ->check(CLI::PositiveNumber);
  app->add_flag("--absolute", args->absolute, "--tolerance is a distance, not a fraction of the diagonal")->needs(t);
  app->add_option("--max-control-points", args->max_control_points, "highest control-point count tried for --tolerance")
      ->check(CLI::Range(4, 200))->capture_default_str();
  app->add_option("--subdivide", args->subdivide, "split every patch into four quads this many times before fitting")
      ->check(CLI::Range(0, 6))->capture_default_str();
  app->add_option("--max-subdivisions", args->max_subdivisions,
                  "with --tolerance: subdivide the layout (every quad into four) at most this many times, with n fixed,"
                  " before raising n")
      ->check(CLI::Range(0, 6))->capture_default_str();
  const std::map<std::string, Parametrization> methods{
      {"coons", Parametrization::coons}, {"harmonic", Parametrization::harmonic}, {"auto", Parametrization::automatic}};
  app->add_option("--parametrization", args->parametrization,
                  "initial parameters: coons (the paper's projection onto the boundary surface), harmonic (mean-value map, never folds)"
                  " or auto (coons unless it folds)")
      ->transform(CLI::CheckedTransformer(methods, CLI::ignore_case));
  app->add_option("--smoothing", args->smoothing, "thin-plate fairness weight (scale-free; 0: none)")->check(CLI::NonNegativeNumber)->capture_default_str();
  app->add_option("--corrections", args->corrections,
                  "parameter corrections at most (paper 3.2, Step 2: every point projected onto its fitted patch, then refitted;"
                  " the best fit is kept); 0: fit once at the initial parameters")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  app->add_option("--min-improvement", args->min_improvement,
                  "stop correcting once a round lowers the RMS point distance by less than this fraction of it; 0: only at --corrections")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  app->add_option("--relaxation", args->relaxation,
                  "over-relaxed parameter correction: from the second correction on, every point's parameters move this many times"
                  " the way its projection moved them (1: the paper's plain correction; a refit that is no better is redone plain)")
      ->check(CLI::Range(1.0, 2.0))->capture_default_str();
  app->add_option("--degree", args->degree,
                  "spline degree in u and v (3: cubic, the paper's); --control-points must be at least degree + 1")
      ->check(CLI::Range(1, max_spline_degree))->capture_default_str();
  app->add_option("--threads", args->threads, "worker threads (default: all cores); results do not depend on it")->check(CLI::NonNegativeNumber);
  app->add_option("-o,--output", args->outputs, "output file(s) by extension: .step/.stp, .iges/.igs, .obj, .json (several allowed)");
  app->add_option("--deviation", args->deviation, "output PLY: the input mesh coloured by distance to the surfaces, with the distance per vertex");
  app->add_option("--deviation-scale", args->deviation_scale, "distance shown red in --deviation (default: the tolerance, else the largest deviation)")
      ->check(CLI::PositiveNumber);
  app->add_option("--units", args->units, "length unit declared in STEP/IGES: mm cm m in ft")->capture_default_str();
  app->add_option("--product", args->product, "product name in STEP/IGES (default: the input's file name)");
  app->add_option("--obj-resolution", args->obj_resolution, "OBJ output: segments per patch side")->check(CLI::Range(1, 1000))->capture_default_str();
  app->add_option("--report", args->report, "write a JSON report");
  args->progress.add_to(*app);
  return {app, [args] { return run_fit(*args); }};
}

}  // namespace meshfit::cli
