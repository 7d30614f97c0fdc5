// meshfit fit INPUT -o OUT... : the whole job. Read and check the mesh, segment it (or load a
// layout), apply an edit script, make every patch a quad, fit the B-spline network and write it
// (STEP, IGES, OBJ, JSON), with a deviation picture and a JSON report.

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cli_common.h"
#include "progress.h"
#include "meshfit/core/error.h"
#include "meshfit/core/stopwatch.h"
#include "meshfit/export/deviation_ply.h"
#include "meshfit/export/export_network.h"
#include "meshfit/fit/fit_layout.h"
#include "meshfit/layout/layout_json.h"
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

nlohmann::json shape_json(const ShapeSummary& s) {
  return {{"faces", s.faces},           {"shells", s.shells},
          {"closed_shells", s.closed_shells}, {"solids", s.solids},
          {"volume", s.volume},         {"free_edges", s.free_edges},
          {"free_edge_loops", s.free_edge_loops}, {"valid", s.valid}};
}

int run_fit(const FitArgs& args) {
  const Stopwatch start;
  // --threads N: the work runs in an arena of N threads, more than the cores if asked (the
  // global limit is raised with it), so that results can be checked not to depend on it.
  std::optional<tbb::global_control> threads;
  if (args.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(args.threads));
  tbb::task_arena arena(args.threads > 0 ? args.threads : tbb::task_arena::automatic);
  Progress progress(args.progress.quiet, args.progress.force);
  const auto report_fraction = [&progress](double f) { progress.fraction(f); };
  const auto report_stage = [&progress](std::string_view stage) { progress.stage(std::string(stage)); };
  nlohmann::json wall = nlohmann::json::object(), cpu = nlohmann::json::object();

  // 0. Everything that can be checked before the work: output extensions, the unit, the scripts.
  std::vector<std::filesystem::path> outputs(args.outputs.begin(), args.outputs.end());
  for (const auto& o : outputs) export_format(o);  // InvalidInputError for an unknown extension
  ExportOptions export_options;
  export_options.cad.units = parse_length_unit(args.units);
  export_options.obj_resolution = args.obj_resolution;
  FitMeshOptions options;
  if (!args.edits.empty()) options.edits = read_edit_script(args.edits);

  // 1. Read and check the mesh.
  progress.stage("read");
  const LoadedMesh loaded = load_mesh_or_throw(args.input.input, args.input.load_options());
  wall["read"] = loaded.read_seconds;
  wall["build"] = loaded.build_seconds;
  cpu["read"] = loaded.read_cpu_seconds;
  cpu["build"] = loaded.build_cpu_seconds;
  const std::shared_ptr<const SurfaceMesh> input(std::shared_ptr<const SurfaceMesh>(), &loaded.build.mesh);
  Stopwatch t;
  const MeshInfo info = compute_mesh_info(*input);
  wall["info"] = t.wall_seconds();
  cpu["info"] = t.cpu_seconds();
  if (!args.product.empty()) export_options.cad.product_name = args.product;
  else export_options.cad.product_name = std::filesystem::path(loaded.source).stem().string();

  // 2. The layout: segmented (paper 2.1-2.3; without an edit script, again without the default
  // crease / size corners when it cannot be built or made all quads with them) or loaded.
  const SegmentLayoutOptions segment_options = args.segmentation.options();
  options.segmentations = {segment_options};
  for (SegmentLayoutOptions& o : args.segmentation.fallbacks(segment_options)) options.segmentations.push_back(std::move(o));
  if (progress.enabled())
    for (SegmentLayoutOptions& o : options.segmentations) o.progress = report_fraction;
  if (!args.layout.empty()) {
    progress.stage("layout");
    t = {};
    options.layout = load_layout_for(args.layout, input, segment_options);  // on the input or its working mesh
    wall["layout"] = t.wall_seconds();
    cpu["layout"] = t.cpu_seconds();
  }

  // 3-6. The edits (paper 2.4), quads only, cut and fit (paper 3; with a tolerance, the layout is
  // first subdivided up to --max-subdivisions times with n fixed, then n is raised), deviation.
  FitOptions& fit_options = options.fit.fit;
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
  options.fit.quadrangulate = args.segmentation.quadrangulate_options();
  options.fit.subdivide = args.subdivide;
  options.fit.max_subdivisions = args.max_subdivisions;
  options.fit.stage = report_stage;
  options.stage = report_stage;
  const MeshFit mesh_fit = arena.execute([&] { return fit_mesh(input, options); });
  const LayoutFit& fit = mesh_fit.fit;
  const SegmentLayoutOptions& segmented_with = options.segmentations[mesh_fit.segmentation];
  if (args.layout.empty()) {
    wall["tiles"] = mesh_fit.tiles_seconds;  // the CPU time is the sum, "segment"
    wall["layout"] = mesh_fit.layout_seconds;
    cpu["segment"] = mesh_fit.segment_cpu_seconds;
  }
  if (options.edits) {
    wall["edits"] = mesh_fit.edits_seconds;
    cpu["edits"] = mesh_fit.edits_cpu_seconds;
  }
  for (const auto& [name, stage] : {std::pair{"quadrangulate", &FitStageSeconds::quadrangulate}, {"subdivide", &FitStageSeconds::subdivide},
                                    {"cut", &FitStageSeconds::cut}, {"fit", &FitStageSeconds::fit}, {"deviation", &FitStageSeconds::deviation}}) {
    wall[name] = fit.wall.*stage;
    cpu[name] = fit.cpu.*stage;
  }
  const FitReport& fr = fit.result.report;
  const MaxRms& dev = fit.deviation;

  // 7. Outputs: the shape is built and checked once, each file is written whole or not at all.
  progress.stage("export");
  t = {};
  std::optional<ShapeSummary> shape;
  if (progress.enabled()) export_options.progress = report_fraction;
  if (!outputs.empty()) shape = export_network(outputs, fit.result.network, fit.input.patch_sides, export_options);
  if (!args.deviation.empty()) {
    const double scale = args.deviation_scale ? *args.deviation_scale : fr.tolerance ? *fr.tolerance : std::max(dev.max, 1e-300);
    write_deviation_ply(args.deviation, *input, fit.vertex_distances(), scale);
  }
  wall["export"] = t.wall_seconds();
  cpu["export"] = t.cpu_seconds();
  progress.done();
  wall["total"] = start.wall_seconds();
  cpu["total"] = start.cpu_seconds();

  const double diagonal = info.diagonal;
  auto relative = [&](double d) { return diagonal > 0 ? d / diagonal : 0.0; };
  const QuadrangulateReport& quads = fit.quadrangulation;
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
    j["tiles"] = mesh_fit.tiles;
    j["refinements"] = mesh_fit.refinements;
    j["working_mesh"] = {{"vertices", mesh_fit.working_vertices}, {"faces", mesh_fit.working_faces}, {"split_edges", mesh_fit.working_split_edges},
                         {"because", mesh_fit.working_because}};
    j["corners"] = fit.fitted.n_alive_corners();
    j["corners_before_quadrangulation"] = mesh_fit.corners;
    j["patches"] = fit.input.n_patches();
    j["quadrangulation"] = quadrangulate_json(quads);
    j["segmentation_fallbacks"] = mesh_fit.fallbacks;
    j["subdivisions"] = fit.subdivisions;
    if (!fit.subdivision_stopped.empty()) j["subdivision_stopped"] = fit.subdivision_stopped;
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
    j["deviation"] = {{"vertices", fit.deviation_vertices}, {"max", dev.max}, {"rms", dev.rms},
                      {"max_relative", relative(dev.max)}, {"rms_relative", relative(dev.rms)}};
    nlohmann::json per_patch = nlohmann::json::array();
    for (const auto& p : fr.patches)
      per_patch.push_back({{"points", p.n_points}, {"max", p.max_distance}, {"rms", p.rms_distance}, {"flipped_faces", p.flipped_faces}});
    j["per_patch"] = per_patch;
    if (shape) j["shape"] = shape_json(*shape);
    j["outputs"] = args.outputs;
    if (!args.deviation.empty()) j["deviation_ply"] = args.deviation;
    j["problems"] = problems_json(loaded.build);
    j["seconds"] = wall;
    j["fit_seconds"] = {{"parametrization", fr.seconds.parametrization}, {"assembly", fr.seconds.assembly},
                        {"solve", fr.seconds.solve}, {"projection", fr.seconds.projection}, {"total", fr.seconds.total}};
    j["cpu_seconds"] = cpu;
    j["peak_rss_bytes"] = peak_rss_bytes();
    write_json_file(args.report, j);
  }

  if (!args.progress.quiet) {
    std::cout << "mesh: " << input->n_faces() << " faces, " << info.components.size() << " components, diagonal " << diagonal << "\n";
    if (mesh_fit.working_faces != input->n_faces())
      std::cout << "working mesh: " << mesh_fit.working_faces << " faces (" << mesh_fit.working_split_edges << " long edges split, "
                << mesh_fit.refinements << " refinement passes)\n";
    std::cout << "patches: " << fit.input.n_patches() << " quads (" << quads.triangles_before << " triangles merged or split";
    if (fit.subdivisions) std::cout << ", subdivided " << fit.subdivisions << " times";
    std::cout << "), " << fit.fitted.n_alive_corners() << " corners\n";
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
    std::cout << "time: " << wall["total"].get<double>() << " s\n";
  }
  if (!mesh_fit.fallbacks.empty() && !args.progress.quiet)
    std::cerr << "meshfit: note: segmented again with --crease-angle " << segmented_with.tiles.tiles.crease_angle << " --patch-size "
              << segmented_with.tiles.tiles.max_tile_radius << " (" << mesh_fit.fallbacks.back() << ")\n";
  if (!fit.subdivision_stopped.empty() && !args.progress.quiet)
    std::cerr << "meshfit: note: the layout could not be subdivided further (" << fit.subdivision_stopped << "); raised n instead\n";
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
