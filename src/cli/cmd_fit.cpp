// meshfit fit INPUT -o OUT... : the whole job. Read and check the mesh, segment it (or load a
// layout), apply an edit script, make every patch a quad, fit the B-spline network and write it
// (STEP, IGES, OBJ, JSON), with a deviation picture and a JSON report.

#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "cli_common.h"
#include "progress.h"
#include "meshfit/pipeline/fit_job.h"

namespace meshfit::cli {
namespace {

struct FitArgs {
  InputOptions input;
  FitSettings settings;
  ProgressArgs progress;
};

int run_fit(const FitArgs& args) {
  const FitSettings& s = args.settings;
  Progress progress(args.progress.quiet, args.progress.force);
  FitJobCallbacks callbacks;
  callbacks.stage = [&progress](std::string_view stage) { progress.stage(std::string(stage)); };
  if (progress.enabled()) callbacks.fraction = [&progress](double f) { progress.fraction(f); };

  // 0. Everything that can be checked before the work: output extensions, the unit, the scripts.
  FitJob job = prepare_fit_job(s);
  // 1. Read and check the mesh. 2-7: the job (fit_job.h).
  progress.stage("read");
  const LoadedMesh loaded = load_mesh_or_throw(args.input.input, args.input.load_options());
  const FitJobResult result = run_fit_job(std::move(job), std::shared_ptr<const LoadedMesh>(std::shared_ptr<const LoadedMesh>(), &loaded), s, callbacks);
  progress.done();
  const MeshFit& mesh_fit = result.fit;
  const LayoutFit& fit = mesh_fit.fit;
  const FitReport& fr = fit.result.report;
  const MaxRms& dev = fit.deviation;
  const std::optional<ShapeSummary>& shape = result.shape;
  const SurfaceMesh& input = loaded.build.mesh;
  const MeshInfo& info = result.info;
  const double diagonal = info.diagonal;
  auto relative = [&](double d) { return diagonal > 0 ? d / diagonal : 0.0; };
  const QuadrangulateReport& quads = fit.quadrangulation;

  if (!args.progress.quiet) {
    std::cout << "mesh: " << input.n_faces() << " faces, " << info.components.size() << " components, diagonal " << diagonal << "\n";
    // What --repair changed, with its places (the safe repairs are in the report's problems).
    for (const auto& p : loaded.build.problems)
      if (p.action == ProblemAction::repaired && (p.kind == MeshProblem::non_manifold_edge || p.kind == MeshProblem::non_manifold_vertex))
        std::cout << "repaired: " << p.message << "\n";
    if (mesh_fit.working_faces != input.n_faces())
      std::cout << "working mesh: " << mesh_fit.working_faces << " faces (" << mesh_fit.working_split_edges << " long edges split, "
                << mesh_fit.refinements << " refinement passes)\n";
    std::cout << "patches: " << fit.input.n_patches() << " quads (" << quads.triangles_before << " triangles merged or split";
    if (fit.subdivisions) std::cout << ", subdivided " << fit.subdivisions << " times";
    std::cout << "), " << fit.fitted.n_alive_corners() << " corners\n";
    std::cout << "fit: ";
    if (fr.uniform) std::cout << fr.control_points << "x" << fr.control_points << " control points per patch";
    else std::cout << "up to " << fr.control_points << " control points per side (per strip of patches, " << fr.strips << " strips)";
    std::cout << ", degree " << fr.degree << ", " << parametrization_name(fr.parametrization) << " parameters, " << fr.corrections
              << " corrections, " << fr.n_unknowns << " control points in all\n";
    std::cout << "deviation: max " << dev.max << " (" << relative(dev.max) << " of the diagonal), rms " << dev.rms << " ("
              << relative(dev.rms) << ")\n";
    if (fr.tolerance)
      std::cout << "tolerance: " << *fr.tolerance << (fr.tolerance_met ? " met" : " NOT met (raise --max-control-points)") << "\n";
    std::cout << "C0 gap between neighbouring patches: " << fr.c0_gap << "\n";
    const ContinuityReport& cr = fr.continuity;
    std::cout << "continuity: " << continuity_name(cr.continuity) << "; normal jump over " << cr.smooth_curves << " smooth curves: median "
              << cr.smooth_median << ", p95 " << cr.smooth_p95 << ", max " << cr.smooth_max << " degrees; " << cr.crease_curves
              << " crease curves\n";
    if (shape)
      std::cout << "shape: " << shape->faces << " faces, " << shape->shells << " shells (" << shape->closed_shells << " closed), "
                << shape->solids << " solids, " << shape->free_edges << " free edges\n";
    for (const auto& o : s.outputs) std::cout << "written: " << o << "\n";
    if (!s.deviation.empty()) std::cout << "written: " << s.deviation << "\n";
    std::cout << "time: " << result.report["seconds"]["total"].get<double>() << " s\n";
  }
  if (!mesh_fit.fallbacks.empty() && !args.progress.quiet) {
    const SegmentLayoutOptions& segmented_with = result.segmentation;
    std::cerr << "meshfit: note: segmented again with --crease-angle " << segmented_with.tiles.tiles.crease_angle << " --patch-size "
              << segmented_with.tiles.tiles.max_tile_radius << " (" << mesh_fit.fallbacks.back() << ")\n";
  }
  if (!mesh_fit.boundary_fans_because.empty() && !args.progress.quiet)
    std::cerr << "meshfit: note: tiles grown with boundary fans, the paper's rules failed on this mesh's holes ("
              << mesh_fit.boundary_fans_because << ")\n";
  if (!fit.subdivision_stopped.empty() && !args.progress.quiet)
    std::cerr << "meshfit: note: the layout could not be subdivided further (" << fit.subdivision_stopped << "); raised n instead\n";
  if (!fr.tolerance_met)
    std::cerr << "meshfit: warning: the tolerance " << *fr.tolerance << " was not met with up to " << s.max_control_points
              << " control points per side (max vertex deviation " << fr.data_max_distance << "); raise --max-control-points or segment finer\n";
  return 0;
}

}  // namespace

Command add_fit_command(CLI::App& parent) {
  auto args = std::make_shared<FitArgs>();
  CLI::App* app = parent.add_subcommand("fit", "Fit a network of B-spline patches (cubic unless --degree) to a mesh and write it as STEP, IGES, OBJ or JSON");
  args->input.add_to(*app);
  add_segmentation_options(*app, args->settings.segmentation, true);
  app->add_option("--layout", args->settings.layout, "use this patch layout (meshfit-layout/1, from `meshfit segment -o` or `meshfit edit`) instead of segmenting");
  app->add_option("--edits", args->settings.edits, "edit script (meshfit-edits/1) applied to the layout before fitting");
  app->add_option("--control-points", args->settings.control_points, "control points per patch side (the same for every patch; with --tolerance, the first tried)")
                ->check(CLI::Range(FitSettings::control_points_range.min, FitSettings::control_points_range.max));
  auto* t = app->add_option("--tolerance", args->settings.tolerance,
                            "largest allowed vertex deviation, relative to the bounding-box diagonal unless --absolute; "
                            "raises the control points until it is met (see --refine)")
                ->check(CLI::PositiveNumber);
  app->add_flag("--absolute", args->settings.absolute, "--tolerance is a distance, not a fraction of the diagonal")->needs(t);
  const std::map<std::string, Refinement> refinements{{"uniform", Refinement::uniform}, {"strips", Refinement::strips}};
  app->add_option("--refine", args->settings.refinement,
                  "with --tolerance: raise only the control points of the strips of patches that miss the tolerance "
                  "(strips: a count per strip) or every patch's together (uniform: one count for all, the paper's fit)")
      ->transform(CLI::CheckedTransformer(refinements, CLI::ignore_case))
      ->default_str("strips")
      ->needs(t);
  app->add_option("--max-control-points", args->settings.max_control_points, "highest control-point count tried for --tolerance")
      ->check(CLI::Range(FitSettings::control_points_range.min, FitSettings::control_points_range.max))->capture_default_str();
  app->add_option("--subdivide", args->settings.subdivide, "split every patch into four quads this many times before fitting")
      ->check(CLI::Range(FitSettings::subdivide_range.min, FitSettings::subdivide_range.max))->capture_default_str();
  app->add_option("--max-subdivisions", args->settings.max_subdivisions,
                  "with --tolerance: subdivide the layout (every quad into four) at most this many times, with n fixed,"
                  " before raising n")
      ->check(CLI::Range(FitSettings::subdivide_range.min, FitSettings::subdivide_range.max))->capture_default_str();
  const std::map<std::string, Parametrization> methods{
      {"coons", Parametrization::coons}, {"harmonic", Parametrization::harmonic}, {"auto", Parametrization::automatic}};
  app->add_option("--parametrization", args->settings.parametrization,
                  "initial parameters: coons (the paper's projection onto the boundary surface), harmonic (mean-value map, never folds)"
                  " or auto (coons unless it folds)")
      ->transform(CLI::CheckedTransformer(methods, CLI::ignore_case));
  app->add_option("--smoothing", args->settings.smoothing, "thin-plate fairness weight (scale-free; 0: none)")->check(CLI::Range(0.0, FitOptions::max_smoothing))->capture_default_str();
  app->add_option("--fairness-rounds", args->settings.fairness_rounds,
                  "refits at most, each raising the fairness weight 5x on the patches whose surface comes more than twice as far"
                  " from the mesh between their points as their points are from it (bulges); the round with the least two-sided"
                  " deviation is kept; 0: one weight for all patches")
      ->check(CLI::Range(FitSettings::fairness_rounds_range.min, FitSettings::fairness_rounds_range.max))->capture_default_str();
  app->add_option("--corrections", args->settings.corrections,
                  "parameter corrections at most (paper 3.2, Step 2: every point projected onto its fitted patch, then refitted;"
                  " the best fit is kept); 0: fit once at the initial parameters")
      ->check(CLI::Range(FitSettings::corrections_range.min, FitSettings::corrections_range.max))->capture_default_str();
  app->add_option("--min-improvement", args->settings.min_improvement,
                  "stop correcting once a round lowers the RMS point distance by less than this fraction of it; 0: only at --corrections")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  app->add_option("--relaxation", args->settings.relaxation,
                  "over-relaxed parameter correction: from the second correction on, every point's parameters move this many times"
                  " the way its projection moved them (1: the paper's plain correction; a refit that is no better is redone plain)")
      ->check(CLI::Range(FitSettings::min_relaxation, FitSettings::max_relaxation))->capture_default_str();
  const std::map<std::string, Continuity> continuities{{"g1", Continuity::g1}, {"c0", Continuity::c0}};
  app->add_option("--continuity", args->settings.continuity,
                  "across curves the mesh is smooth along: g1 (tangent planes agree) or c0 (positions only, the paper's fit);"
                  " curves along creases sharper than --crease-angle stay c0")
      ->transform(CLI::CheckedTransformer(continuities, CLI::ignore_case))
      ->default_str("g1");
  app->add_option("--g1-weight", args->settings.g1_weight, "weight of the G1 conditions against the data term of their curve's patches")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app->add_option("--degree", args->settings.degree,
                  "spline degree in u and v (3: cubic, the paper's); --control-points must be at least degree + 1")
      ->check(CLI::Range(FitSettings::degree_range.min, FitSettings::degree_range.max))->capture_default_str();
  app->add_option("--threads", args->settings.threads, "worker threads (default: all cores); results do not depend on it")->check(CLI::NonNegativeNumber);
  app->add_option("-o,--output", args->settings.outputs, "output file(s) by extension: .step/.stp, .iges/.igs, .obj, .json (several allowed)");
  app->add_option("--deviation", args->settings.deviation, "output PLY: the input mesh coloured by distance to the surfaces, with the distance per vertex");
  app->add_option("--deviation-scale", args->settings.deviation_scale, "distance shown red in --deviation (default: the tolerance, else the largest deviation)")
      ->check(CLI::PositiveNumber);
  app->add_option("--units", args->settings.units, "length unit declared in STEP/IGES: mm cm m in ft")->capture_default_str();
  app->add_option("--product", args->settings.product, "product name in STEP/IGES (default: the input's file name)");
  app->add_option("--obj-resolution", args->settings.obj_resolution, "OBJ output: segments per patch side")->check(CLI::Range(FitSettings::obj_resolution_range.min, FitSettings::obj_resolution_range.max))->capture_default_str();
  app->add_option("--report", args->settings.report, "write a JSON report");
  args->progress.add_to(*app);
  return {app, [args] { return run_fit(*args); }};
}

}  // namespace meshfit::cli
