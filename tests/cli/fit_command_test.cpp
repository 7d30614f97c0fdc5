// meshfit fit end to end: the written STEP / IGES read back with OpenCASCADE, reports, options,
// refusals.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/test_support.h"
#include "meshfit/export/read_cad.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/mesh/mesh_info.h"

namespace meshfit {
namespace {

nlohmann::json read_json(const std::filesystem::path& p) { return nlohmann::json::parse(test::read_file(p)); }

struct Fitted {
  test::CliResult run;
  nlohmann::json report;
};

Fitted fit(const std::string& input, const test::TempDir& dir, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"fit", input, "--report", (dir / "report.json").string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  Fitted f{test::run_cli(args), {}};
  if (f.run.exit_code == 0) f.report = read_json(dir / "report.json");
  return f;
}

// The distances from the input's vertices to the nearest read-back face are at most the report's
// (which measures each vertex against its own patches: tests/export's check_cad_export compares
// those exactly) and close to them.
void expect_deviation_matches(const std::string& input, const BrepShape& shape, const nlohmann::json& report) {
  const LoadedMesh mesh = load_mesh_or_throw(input);
  std::vector<Vec3> points;
  for (std::size_t v = 0; v < mesh.build.mesh.n_vertices(); ++v) points.push_back(mesh.build.mesh.position(Vertex(v)));
  const std::vector<double> d = distances_to_faces(shape, points);
  double max = 0, sum = 0;
  for (double x : d) max = std::max(max, x), sum += x * x;
  const double diagonal = report["diagonal"].get<double>();
  const double report_max = report["deviation"]["max"].get<double>(), report_rms = report["deviation"]["rms"].get<double>();
  const double rms = std::sqrt(sum / static_cast<double>(d.size()));
  EXPECT_LE(max, report_max + 1e-9 * diagonal);
  EXPECT_LE(rms, report_rms + 1e-9 * diagonal);
  EXPECT_GT(max, 0.9 * report_max);
  EXPECT_GT(rms, 0.9 * report_rms);
  // The other way, surface -> mesh: the report's samples, its worst patch the one of the largest
  // per-patch figure, relative to the diagonal like the deviation.
  const nlohmann::json& s2m = report["surface_to_mesh"];
  EXPECT_GT(s2m["samples"].get<std::size_t>(), 16 * report["patches"].get<std::size_t>());
  EXPECT_GT(s2m["max"].get<double>(), 0);
  EXPECT_NEAR(s2m["max_relative"].get<double>(), s2m["max"].get<double>() / diagonal, 1e-12);
  EXPECT_LE(s2m["rms"].get<double>(), s2m["max"].get<double>());
  double patch_max = 0;
  std::size_t worst = 0;
  for (std::size_t p = 0; p < report["per_patch"].size(); ++p)
    if (const double m = report["per_patch"][p]["surface_to_mesh_max"].get<double>(); m > patch_max) patch_max = m, worst = p;
  EXPECT_EQ(patch_max, s2m["max"].get<double>());
  EXPECT_EQ(worst, s2m["worst_patch"].get<std::size_t>());
}

TEST(FitCommand, closed_mesh_gives_a_valid_closed_solid_in_step_and_iges) {
  test::TempDir dir;
  const Fitted f = fit("shape:icosphere", dir, {"-o", (dir / "s.step").string(), "-o", (dir / "s.igs").string()});
  ASSERT_EQ(f.run.exit_code, 0) << f.run.err;
  const std::size_t patches = f.report["patches"].get<std::size_t>();
  EXPECT_GE(patches, 2u);
  EXPECT_EQ(f.report["c0_gap"].get<double>(), 0.0);
  const ShapeSummary step = summarize_shape(read_cad(dir / "s.step"));
  EXPECT_TRUE(step.valid) << step.check_message;
  EXPECT_EQ(step.faces, patches);
  EXPECT_EQ(step.solids, 1u);
  EXPECT_EQ(step.closed_shells, 1u);
  EXPECT_EQ(step.free_edges, 0u);
  EXPECT_GT(step.volume, 0);
  EXPECT_EQ(f.report["shape"]["solids"].get<std::size_t>(), 1u);
  const ShapeSummary iges = summarize_shape(read_cad(dir / "s.igs"));
  EXPECT_TRUE(iges.valid) << iges.check_message;
  EXPECT_EQ(iges.faces, patches);
  expect_deviation_matches("shape:icosphere", read_cad(dir / "s.step"), f.report);
}

TEST(FitCommand, open_mesh_keeps_its_boundary_loops_as_free_edges) {
  test::TempDir dir;
  const Fitted f = fit("shape:cylinder", dir, {"-o", (dir / "c.step").string()});
  ASSERT_EQ(f.run.exit_code, 0) << f.run.err;
  const ShapeSummary s = summarize_shape(read_cad(dir / "c.step"));
  EXPECT_TRUE(s.valid) << s.check_message;
  EXPECT_EQ(s.faces, f.report["patches"].get<std::size_t>());
  EXPECT_EQ(s.solids, 0u);
  EXPECT_EQ(s.free_edge_loops, 2u);
  EXPECT_EQ(s.open_free_edge_chains, 0u);
  expect_deviation_matches("shape:cylinder", read_cad(dir / "c.step"), f.report);
}

TEST(FitCommand, four_boundary_corners_on_a_disk_give_one_quad_patch) {
  test::TempDir dir;
  test::write_file(dir / "corners.txt", "0 0 0\n1 0 0\n1 1 0\n0 1 0\n");
  const Fitted f = fit("shape:height_field", dir,
                       {"--corners", (dir / "corners.txt").string(), "--control-points", "10", "-o", (dir / "h.json").string()});
  ASSERT_EQ(f.run.exit_code, 0) << f.run.err;
  EXPECT_EQ(f.report["patches"].get<int>(), 1);
  EXPECT_EQ(f.report["control_points"].get<int>(), 10);
  // The surface is z = 0.1 sin(2 pi x) cos(pi y) over the unit square, one cubic patch of 10 x 10
  // control points: 7 spans a side, h = 1/7. Cubic spline approximation is within
  // (5/384) h^4 (max |d^4z/dx^4| + max |d^4z/dy^4|) of it (the interpolant's bound, summed over the
  // two directions), 9.0e-4 or 6.3e-4 of the diagonal; a least-squares fit at the vertices does
  // as well, up to the parametrization's distortion of x and y.
  const double pi = std::numbers::pi;
  const double d4 = 0.1 * std::pow(2 * pi, 4) + 0.1 * std::pow(pi, 4);
  const double bound = 5.0 / 384 * std::pow(1.0 / 7, 4) * d4 / f.report["diagonal"].get<double>();
  EXPECT_LT(f.report["deviation"]["max_relative"].get<double>(), bound);
}

TEST(FitCommand, results_do_not_depend_on_the_thread_count) {
  test::TempDir dir;
  const Fitted one = fit("shape:torus", dir, {"--threads", "1", "-o", (dir / "one.json").string()});
  ASSERT_EQ(one.run.exit_code, 0) << one.run.err;
  const Fitted two = fit("shape:torus", dir, {"--threads", "2", "-o", (dir / "two.json").string()});
  ASSERT_EQ(two.run.exit_code, 0) << two.run.err;
  EXPECT_EQ(test::read_file(dir / "one.json"), test::read_file(dir / "two.json"));
}

// --continuity: g1 (the default) takes the smooth torus's normal jumps to zero but next to the
// layout's extraordinary corners; c0 reports the paper's fit's jumps.
TEST(FitCommand, report_gives_the_continuity_of_g1_and_c0_fits) {
  test::TempDir dir;
  const Fitted g1 = fit("shape:torus", dir);
  ASSERT_EQ(g1.run.exit_code, 0) << g1.run.err;
  const Fitted c0 = fit("shape:torus", dir, {"--continuity", "c0"});
  ASSERT_EQ(c0.run.exit_code, 0) << c0.run.err;
  const nlohmann::json& a = g1.report["continuity"];
  const nlohmann::json& b = c0.report["continuity"];
  EXPECT_EQ(a["mode"], "g1");
  EXPECT_EQ(b["mode"], "c0");
  EXPECT_EQ(a["crease_curves"].get<int>(), 0);
  EXPECT_GT(a["g1_curves"].get<int>(), 0);
  EXPECT_EQ(b["g1_curves"].get<int>(), 0);
  EXPECT_EQ(a["curves"].size(), a["smooth_curves"].get<std::size_t>());
  EXPECT_LT(a["smooth_median"].get<double>(), 1e-3);
  EXPECT_GT(b["smooth_median"].get<double>(), 0.1);
  EXPECT_LT(a["smooth_p95"].get<double>(), b["smooth_p95"].get<double>());
}

TEST(FitCommand, report_times_every_stage_in_wall_and_cpu_seconds) {
  test::TempDir dir;
  const Fitted f = fit("shape:torus", dir, {"-o", (dir / "t.step").string()});
  ASSERT_EQ(f.run.exit_code, 0) << f.run.err;
  for (const char* stage : {"read", "build", "info", "quadrangulate", "cut", "fit", "deviation", "export", "total"}) {
    for (const char* clock : {"seconds", "cpu_seconds"}) {
      ASSERT_TRUE(f.report[clock].contains(stage)) << clock << " " << stage;
      EXPECT_GE(f.report[clock][stage].get<double>(), 0.0) << clock << " " << stage;
      EXPECT_LE(f.report[clock][stage].get<double>(), f.report[clock]["total"].get<double>()) << clock << " " << stage;
    }
  }
  EXPECT_TRUE(f.report["seconds"].contains("tiles") && f.report["seconds"].contains("layout"));
  EXPECT_TRUE(f.report["cpu_seconds"].contains("segment"));
  EXPECT_GT(f.report["cpu_seconds"]["total"].get<double>(), 0.0);
  for (const char* part : {"parametrization", "assembly", "solve", "projection", "total"})
    EXPECT_GE(f.report["fit_seconds"][part].get<double>(), 0.0) << part;
}

TEST(FitCommand, a_saved_layout_fits_like_the_segmentation_it_came_from) {
  test::TempDir dir;
  ASSERT_EQ(test::run_cli({"segment", "shape:genus2", "-o", (dir / "layout.json").string()}).exit_code, 0);
  const Fitted direct = fit("shape:genus2", dir, {"-o", (dir / "direct.json").string()});
  ASSERT_EQ(direct.run.exit_code, 0) << direct.run.err;
  const Fitted loaded = fit("shape:genus2", dir, {"--layout", (dir / "layout.json").string(), "-o", (dir / "loaded.json").string()});
  ASSERT_EQ(loaded.run.exit_code, 0) << loaded.run.err;
  EXPECT_EQ(test::read_file(dir / "direct.json"), test::read_file(dir / "loaded.json"));
}

TEST(FitCommand, edits_are_applied_before_fitting) {
  test::TempDir dir;
  // Splitting every triangle into three quads (no merging) gives more patches than the default.
  const Fitted plain = fit("shape:icosphere", dir, {});
  ASSERT_EQ(plain.run.exit_code, 0) << plain.run.err;
  test::write_file(dir / "bad.json", R"({"format": "meshfit-edits/1", "edits": [{"op": "merge", "patches": [0, 0]}]})");
  const Fitted bad = fit("shape:icosphere", dir, {"--edits", (dir / "bad.json").string(), "-o", (dir / "x.step").string()});
  EXPECT_EQ(bad.run.exit_code, 3);
  EXPECT_NE(bad.run.err.find("edit 0 (merge)"), std::string::npos) << bad.run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.step"));
  test::write_file(dir / "q.json", R"({"format": "meshfit-edits/1", "edits": [{"op": "quadrangulate"}]})");
  const Fitted edited = fit("shape:icosphere", dir, {"--edits", (dir / "q.json").string()});
  ASSERT_EQ(edited.run.exit_code, 0) << edited.run.err;
  EXPECT_EQ(edited.report["patches"], plain.report["patches"]);
}

TEST(FitCommand, corrections_and_min_improvement_bound_the_parameter_corrections) {
  test::TempDir dir;
  const Fitted none = fit("shape:torus", dir, {"--corrections", "0"});
  ASSERT_EQ(none.run.exit_code, 0) << none.run.err;
  EXPECT_EQ(none.report["corrections"].get<int>(), 0);
  EXPECT_EQ(none.report["rms_history"].size(), 1u);
  // Two rounds, however small their gains: each lowers the RMS of the fit points.
  const Fitted two = fit("shape:torus", dir, {"--corrections", "2", "--min-improvement", "0"});
  ASSERT_EQ(two.run.exit_code, 0) << two.run.err;
  EXPECT_EQ(two.report["corrections"].get<int>(), 2);
  const auto h = two.report["rms_history"].get<std::vector<double>>();
  ASSERT_EQ(h.size(), 3u);
  EXPECT_LT(h[1], h[0]);
  EXPECT_LT(h[2], h[1]);
  EXPECT_DOUBLE_EQ(h[0], none.report["rms_history"][0].get<double>());  // the same first fit
  EXPECT_DOUBLE_EQ(two.report["fit_points"]["rms"].get<double>(), h[2]);
  // A large minimum gain stops after the first round whose gain is below it (counted: it is kept).
  const Fitted coarse = fit("shape:torus", dir, {"--min-improvement", "0.5"});
  ASSERT_EQ(coarse.run.exit_code, 0) << coarse.run.err;
  EXPECT_EQ(coarse.report["corrections"].get<int>(), 1);
  const Fitted plain = fit("shape:torus", dir);
  ASSERT_EQ(plain.run.exit_code, 0) << plain.run.err;
  EXPECT_GT(plain.report["corrections"].get<int>(), 2);
  EXPECT_LT(plain.report["fit_points"]["rms"].get<double>(), h[2]);
  // Out of range: refused before any work.
  EXPECT_EQ(fit("shape:torus", dir, {"--corrections", "-1"}).run.exit_code, 2);
  EXPECT_EQ(fit("shape:torus", dir, {"--min-improvement", "2"}).run.exit_code, 2);
}

TEST(FitCommand, relaxation_over_relaxes_the_parameter_corrections) {
  test::TempDir dir;
  const std::vector<std::string> six{"--corrections", "6", "--min-improvement", "0"};
  const Fitted plain = fit("shape:torus", dir, six);
  ASSERT_EQ(plain.run.exit_code, 0) << plain.run.err;
  EXPECT_EQ(plain.report["relaxation"].get<double>(), 1.0);
  std::vector<std::string> relaxed_args = six;
  relaxed_args.insert(relaxed_args.end(), {"--relaxation", "1.8"});
  const Fitted relaxed = fit("shape:torus", dir, relaxed_args);
  ASSERT_EQ(relaxed.run.exit_code, 0) << relaxed.run.err;
  EXPECT_EQ(relaxed.report["relaxation"].get<double>(), 1.8);
  EXPECT_EQ(relaxed.report["relaxation_retries"].get<int>(), 0);
  const auto hp = plain.report["rms_history"].get<std::vector<double>>();
  const auto hr = relaxed.report["rms_history"].get<std::vector<double>>();
  ASSERT_EQ(hp.size(), 7u);
  ASSERT_EQ(hr.size(), 7u);
  EXPECT_DOUBLE_EQ(hr[1], hp[1]);  // the first correction is a plain one
  EXPECT_LT(hr[6], hp[6]);
  EXPECT_EQ(fit("shape:torus", dir, {"--relaxation", "0.5"}).run.exit_code, 2);
  EXPECT_EQ(fit("shape:torus", dir, {"--relaxation", "2.5"}).run.exit_code, 2);
}

TEST(FitCommand, smoothing_past_its_range_is_a_bad_option_not_a_solver_failure) {
  // Given a smoothing weight past 1e6 (near 1e15 the normal matrix loses the data term and the
  // solver failed with exit 1), the tool refuses the option before any work.
  test::TempDir dir;
  const Fitted f = fit("shape:torus", dir, {"--smoothing", "1e308"});
  EXPECT_EQ(f.run.exit_code, 2);
  EXPECT_NE(f.run.err.find("--smoothing"), std::string::npos) << f.run.err;
}

TEST(FitCommand, degree_sets_the_splines_degree_and_the_fewest_control_points_it_needs) {
  test::TempDir dir;
  const Fitted cubic = fit("shape:torus", dir);
  ASSERT_EQ(cubic.run.exit_code, 0) << cubic.run.err;
  for (const int degree : {2, 5}) {
    const auto json = dir / (std::to_string(degree) + "-degree.json");
    const Fitted f = fit("shape:torus", dir, {"--degree", std::to_string(degree), "-o", json.string(), "-o", (dir / "d.step").string()});
    ASSERT_EQ(f.run.exit_code, 0) << f.run.err;
    EXPECT_EQ(f.report["degree"].get<int>(), degree);
    EXPECT_EQ(f.report["control_points"].get<int>(), 8);
    EXPECT_EQ(read_json(json)["degree"].get<int>(), degree);
    EXPECT_TRUE(f.report["shape"]["valid"].get<bool>());
    EXPECT_EQ(f.report["shape"]["closed_shells"].get<int>(), 1);
    EXPECT_EQ(f.report["c0_gap"].get<double>(), 0.0);
    // The degree changes the spline space only: on the same layout with the same 8 x 8 control
    // points, a quadratic (6 spans a side) or quintic (3 spans) fit is to be about as close as the
    // default cubic one (5 spans), within 25 % of its deviation, and within the README's 0.62 % of
    // the diagonal at n = 8.
    const double max_relative = f.report["deviation"]["max_relative"].get<double>();
    EXPECT_LT(max_relative, 1.25 * cubic.report["deviation"]["max_relative"].get<double>());
    EXPECT_LT(max_relative, 0.0062);
  }
  // Without --control-points a high degree gets degree + 1 of them; with too few, a clear refusal.
  const Fitted high = fit("shape:torus", dir, {"--degree", "9"});
  ASSERT_EQ(high.run.exit_code, 0) << high.run.err;
  EXPECT_EQ(high.report["control_points"].get<int>(), 10);
  // The summary says the degree.
  const test::CliResult shown = test::run_cli({"fit", "shape:torus", "--degree", "2", "--corrections", "1"});
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_NE(shown.out.find("8x8 control points per patch, degree 2, "), std::string::npos) << shown.out;
  const Fitted few = fit("shape:torus", dir, {"--degree", "4", "--control-points", "4"});
  EXPECT_EQ(few.run.exit_code, 3);
  EXPECT_NE(few.run.err.find("at least degree + 1 = 5"), std::string::npos) << few.run.err;
  EXPECT_EQ(fit("shape:torus", dir, {"--degree", "0"}).run.exit_code, 2);
}

TEST(FitCommand, subdividing_the_layout_makes_four_quads_of_each_and_fits_closer) {
  test::TempDir dir;
  const Fitted plain = fit("shape:torus", dir, {"--control-points", "5"});
  ASSERT_EQ(plain.run.exit_code, 0) << plain.run.err;
  const Fitted finer = fit("shape:torus", dir, {"--control-points", "5", "--subdivide", "1", "-o", (dir / "t.step").string()});
  ASSERT_EQ(finer.run.exit_code, 0) << finer.run.err;
  EXPECT_EQ(finer.report["patches"].get<std::size_t>(), 4 * plain.report["patches"].get<std::size_t>());
  EXPECT_EQ(finer.report["subdivisions"].get<int>(), 1);
  EXPECT_LT(finer.report["deviation"]["max"].get<double>(), plain.report["deviation"]["max"].get<double>());
  EXPECT_EQ(finer.report["shape"]["solids"].get<int>(), 1);
  // With a tolerance the layout is subdivided before n is raised.
  const Fitted tol = fit("shape:torus", dir, {"--tolerance", "2e-3", "--control-points", "5"});
  ASSERT_EQ(tol.run.exit_code, 0) << tol.run.err;
  EXPECT_TRUE(tol.report["tolerance_met"].get<bool>());
  EXPECT_LE(tol.report["fit_points"]["max"].get<double>(), 2e-3 * tol.report["diagonal"].get<double>());
  EXPECT_GE(tol.report["subdivisions"].get<int>(), 1);
}

TEST(FitCommand, deviation_ply_has_a_distance_per_input_vertex) {
  test::TempDir dir;
  const Fitted f = fit("shape:icosphere", dir, {"--deviation", (dir / "d.ply").string()});
  ASSERT_EQ(f.run.exit_code, 0) << f.run.err;
  const std::string ply = test::read_file(dir / "d.ply");
  EXPECT_NE(ply.find("element vertex " + std::to_string(f.report["vertices"].get<std::size_t>())), std::string::npos);
  EXPECT_NE(ply.find("property double deviation"), std::string::npos);
}

TEST(FitCommand, progress_shows_percentages_for_the_segment_and_export_stages_and_quiet_shows_nothing) {
  test::TempDir dir;
  const std::vector<std::string> args = {"fit", "shape:icosphere", "-o", (dir / "s.step").string(), "-o", (dir / "s.json").string()};
  // Forced (stderr is a file here): every whole percent of the stages that report one.
  std::vector<std::string> forced = args;
  forced.push_back("--progress");
  const test::CliResult shown = test::run_cli(forced);
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  for (const char* stage : {"segment", "export"}) {
    const std::vector<int> p = test::stage_percentages(shown.err, stage);
    ASSERT_FALSE(p.empty()) << stage << " in:\n" << shown.err;
    EXPECT_TRUE(std::is_sorted(p.begin(), p.end())) << stage;
    EXPECT_TRUE(std::any_of(p.begin(), p.end(), [](int x) { return x > 0 && x < 100; })) << stage << ": no percentage on the way";
    EXPECT_EQ(p.back(), 100) << stage;
  }
  EXPECT_NE(shown.err.find("export           done in"), std::string::npos) << shown.err;
  EXPECT_NE(test::expect_no_progress_unless_forced(args).out.find("patches: "), std::string::npos);
}

TEST(FitCommand, bad_outputs_are_refused_and_nothing_is_left) {
  test::TempDir dir;
  const Fitted unknown = fit("shape:icosphere", dir, {"-o", (dir / "a.step").string(), "-o", (dir / "b.xyz").string()});
  EXPECT_EQ(unknown.run.exit_code, 3);
  EXPECT_NE(unknown.run.err.find("b.xyz"), std::string::npos) << unknown.run.err;
  const Fitted unwritable = fit("shape:icosphere", dir, {"-o", (dir / "a.step").string(), "-o", (dir / "missing" / "b.step").string()});
  EXPECT_EQ(unwritable.run.exit_code, 3);
  EXPECT_NE(unwritable.run.err.find("missing"), std::string::npos) << unwritable.run.err;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename(), "report.json") << "left behind: " << e.path();
  const test::CliResult usage = test::run_cli({"fit", "shape:icosphere", "--absolute"});
  EXPECT_EQ(usage.exit_code, 2);
}

}  // namespace
}  // namespace meshfit
