#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <tbb/global_control.h>

#include "fit_test_meshes.h"
#include "meshfit/core/error.h"
#include "meshfit/fit/fit_patches.h"

namespace meshfit {
namespace {

// The k-th control point of side `side` of a patch, in the side's traversal order.
const Vec3& side_point(const BSplineSurface& s, int side, int k) {
  const int n = s.n_u();
  const int a = side_control_point(side, k, n);
  return s.control_point(a / n, a % n);
}

// The paper's C0 fit (the G1 penalty's weight costs digits of rounding: continuity_test).
TEST(FitPatches, plane_is_fitted_exactly) {
  const auto net = test::grid_network(12, 12, 2, 2);
  const FitResult r = fit_patches(net.mesh, net.input, {.control_points = 5, .continuity = Continuity::c0});
  EXPECT_LT(r.report.max_distance, 1e-12);
  // Shared control points are bitwise equal, so the boundaries meet exactly.
  EXPECT_EQ(r.report.c0_gap, 0.0);
  EXPECT_EQ(r.report.flipped_faces, 0u);
  for (const auto& s : r.network.patches)
    for (const Vec3& c : s.control_points()) EXPECT_NEAR(c.z(), 0.0, 1e-14);
}

TEST(FitPatches, neighbours_share_boundary_control_points_bitwise_on_a_closed_layout) {
  // Given a sphere as 6 quad patches (every curve has two patches)
  const auto net = test::cube_network(10, true);
  const FitResult r = fit_patches(net.mesh, net.input, {.control_points = 7});
  const int n = 7;
  // Then for every curve, its two sides have bitwise equal control points, in opposite directions
  std::vector<std::vector<std::pair<std::size_t, int>>> sides(net.input.n_curves());
  for (std::size_t p = 0; p < net.input.n_patches(); ++p)
    for (int k = 0; k < 4; ++k) sides[net.input.patch_sides[p][static_cast<std::size_t>(k)].curve.index()].push_back({p, k});
  for (std::size_t c = 0; c < sides.size(); ++c) {
    ASSERT_EQ(sides[c].size(), 2u);
    const auto [pa, ka] = sides[c][0];
    const auto [pb, kb] = sides[c][1];
    const bool same_direction = net.input.patch_sides[pa][static_cast<std::size_t>(ka)].forward ==
                                net.input.patch_sides[pb][static_cast<std::size_t>(kb)].forward;
    EXPECT_FALSE(same_direction) << "an oriented closed surface walks each curve both ways";
    for (int i = 0; i < n; ++i) {
      const Vec3& a = side_point(r.network.patches[pa], ka, i);
      const Vec3& b = side_point(r.network.patches[pb], kb, same_direction ? i : n - 1 - i);
      EXPECT_TRUE(a.x() == b.x() && a.y() == b.y() && a.z() == b.z()) << "curve " << c << " point " << i;
    }
  }
  // And the measured gap is exactly 0 (each side's boundary evaluated in the curve's direction)
  EXPECT_EQ(r.report.c0_gap, 0.0);
  for (std::size_t p = 0; p < r.network.patches.size(); ++p)
    for (std::size_t a = 0; a < r.network.patches[p].control_points().size(); ++a)
      EXPECT_EQ(r.network.patches[p].control_points()[a], r.network.unknowns[static_cast<std::size_t>(r.network.map.patch[p][a])]);
}

TEST(FitPatches, parameter_correction_lowers_the_error) {
  const auto net = test::grid_network(24, 24, 2, 2, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
  const FitResult once = fit_patches(net.mesh, net.input, {.control_points = 6, .max_corrections = 0});
  const FitResult corrected = fit_patches(net.mesh, net.input, {.control_points = 6});
  EXPECT_GT(corrected.report.corrections, 0);
  EXPECT_LT(corrected.report.rms_distance, once.report.rms_distance);
  EXPECT_LT(corrected.report.max_distance, once.report.max_distance);
  const auto& h = corrected.report.rms_history;
  for (std::size_t i = 1; i < h.size(); ++i) EXPECT_LE(h[i], h[i - 1]);
}

// Over-relaxed correction (FitOptions::relaxation): the same first correction, then further in the
// same number of corrections; the history still falls at every accepted correction.
TEST(FitPatches, relaxed_correction_gets_further_in_the_same_corrections) {
  const auto net = test::grid_network(24, 24, 2, 2, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
  // The paper's C0 fit, whose corrections this measures.
  const FitOptions plain_options{.control_points = 6, .max_corrections = 10, .min_improvement = 0.0, .continuity = Continuity::c0};
  FitOptions relaxed_options = plain_options;
  relaxed_options.relaxation = 1.8;
  const FitResult plain = fit_patches(net.mesh, net.input, plain_options);
  const FitResult relaxed = fit_patches(net.mesh, net.input, relaxed_options);
  EXPECT_EQ(plain.report.relaxation, 1.0);
  EXPECT_EQ(relaxed.report.relaxation, 1.8);
  ASSERT_EQ(plain.report.corrections, 10);
  ASSERT_EQ(relaxed.report.corrections, 10);
  EXPECT_EQ(relaxed.report.relaxation_retries, 0);
  const auto& h = relaxed.report.rms_history;
  ASSERT_EQ(h.size(), 11u);
  // The first fit and the first correction are plain ones.
  EXPECT_EQ(h[0], plain.report.rms_history[0]);
  EXPECT_EQ(h[1], plain.report.rms_history[1]);
  for (std::size_t i = 1; i < h.size(); ++i) EXPECT_LT(h[i], h[i - 1]);
  // The corrections converge slowly here (the RMS falls by a few per cent in ten), where each
  // correction's step is small and a relaxed one goes w = 1.8 times as far; the first correction is
  // plain in both, so over the ten the relaxed gain is somewhat less than 1.8 times the plain one:
  // at least 1.5 times.
  const double plain_gain = h[0] - plain.report.rms_distance, relaxed_gain = h[0] - relaxed.report.rms_distance;
  EXPECT_GT(relaxed_gain, 1.5 * plain_gain) << plain.report.rms_distance << " plain, " << relaxed.report.rms_distance << " relaxed";
}

// A relaxed refit that is no better is redone from the plain projections (counted), and the
// corrections go on plain: never fewer corrections, nor a worse fit, than stopping there.
TEST(FitPatches, an_overshooting_relaxed_correction_is_redone_plain) {
  const auto net = test::cube_network(6, true);
  const FitOptions plain_options{.control_points = 6, .max_corrections = 20, .min_improvement = 0.0};
  FitOptions relaxed_options = plain_options;
  relaxed_options.relaxation = 2.0;
  const FitResult relaxed = fit_patches(net.mesh, net.input, relaxed_options);
  // w = 2 overshoots on this coarse sphere (at least one retry), and after a retry the corrections
  // are plain (at most one).
  EXPECT_EQ(relaxed.report.relaxation_retries, 1);
  const auto& h = relaxed.report.rms_history;
  ASSERT_EQ(h.size(), static_cast<std::size_t>(relaxed.report.corrections) + 1);
  for (std::size_t i = 1; i < h.size(); ++i) EXPECT_LE(h[i], h[i - 1]);
  // The first relaxed correction is the second, so the retry is at the second or later; the plain
  // ones after it make more than two.
  EXPECT_GT(relaxed.report.corrections, 2);
}

TEST(FitPatches, error_falls_with_the_control_points) {
  // A fine sphere mesh, so the discretization error stays below the spline error.
  const auto net = test::cube_network(40, true);
  double previous = INFINITY;
  std::vector<double> errors;
  for (const int n : {4, 6, 9, 13}) {
    const FitResult r = fit_patches(net.mesh, net.input, {.control_points = n});
    EXPECT_LT(r.report.max_distance, previous) << "n = " << n;
    previous = r.report.max_distance;
    errors.push_back(r.report.max_distance);
  }
  // Roughly fourth order: doubling-ish n divides the error by far more than a second-order fit would.
  EXPECT_GT(errors[0] / errors[2], 10.0);
}

TEST(FitPatches, tolerance_mode_meets_the_tolerance_on_a_sphere) {
  const auto net = test::cube_network(24, true);
  const double tol = 1e-4;
  const FitResult r = fit_patches(net.mesh, net.input, {.control_points = 4, .tolerance = tol});
  EXPECT_TRUE(r.report.tolerance_met);
  ASSERT_TRUE(r.report.tolerance.has_value());
  EXPECT_NEAR(*r.report.tolerance, tol * r.report.diagonal, 1e-15);
  EXPECT_LE(r.report.max_distance, tol * r.report.diagonal);
  EXPECT_GT(r.report.control_points, 4);
  EXPECT_GT(r.report.tried_control_points.size(), 1u);
  for (const auto& p : r.report.patches) EXPECT_LE(p.max_distance, r.report.max_distance);
}

TEST(FitPatches, a_tolerance_is_met_at_the_vertices_not_at_the_points_between_them_on_the_facets) {
  // A coarse sphere: its face centroids and edge midpoints lie on the facets, farther inside the
  // sphere than the tolerance; the vertices are on it. Held to the extra points a fit meets the
  // vertices only by copying the facets, at n = 17.
  const auto net = test::cube_network(6, true);
  const double tol = 1e-3;
  const FitResult r = fit_patches(net.mesh, net.input, {.control_points = 4, .tolerance = tol});
  ASSERT_TRUE(r.report.tolerance_met);
  EXPECT_LE(r.report.data_max_distance, tol * r.report.diagonal);
  EXPECT_LE(r.report.control_points, 8);
  for (const auto& p : r.report.patches) EXPECT_LE(p.data_max_distance, r.report.data_max_distance);
  // Every vertex is a data point here: a vertex count of the mesh's makes no difference ...
  FitOptions all{.control_points = 4, .tolerance = tol};
  all.data_vertices = net.mesh.n_vertices();
  EXPECT_EQ(fit_patches(net.mesh, net.input, all).report.data_max_distance, r.report.data_max_distance);
  // ... and with none the tolerance has nothing to be checked at, so it is met at once.
  all.data_vertices = 0;
  const FitResult none = fit_patches(net.mesh, net.input, all);
  EXPECT_TRUE(none.report.tolerance_met);
  EXPECT_EQ(none.report.data_max_distance, 0.0);
  EXPECT_EQ(none.report.tried_control_points.size(), 1u);
}

TEST(FitPatches, unmet_tolerance_is_reported) {
  const auto net = test::cube_network(8, true);
  const FitResult r = fit_patches(net.mesh, net.input, {.control_points = 4, .tolerance = 1e-9, .max_control_points = 6});
  EXPECT_FALSE(r.report.tolerance_met);
  EXPECT_EQ(r.report.control_points, 6);
  EXPECT_GT(r.report.max_distance, *r.report.tolerance);
}

TEST(FitPatches, result_scales_with_the_mesh) {
  // Given the same sphere network at scale 1 and 1000
  const auto a = test::cube_network(12, true, 1.0);
  const auto b = test::cube_network(12, true, 1000.0);
  // (the paper's C0 fit: with the G1 penalty's weight, rounding differs by up to 2e-9 of the size)
  const FitOptions options{.control_points = 7, .smoothing = 1e-4, .continuity = Continuity::c0};
  const FitResult ra = fit_patches(a.mesh, a.input, options);
  const FitResult rb = fit_patches(b.mesh, b.input, options);
  // Then control points and errors scale by 1000 and the iterations agree
  EXPECT_EQ(ra.report.corrections, rb.report.corrections);
  ASSERT_EQ(ra.network.unknowns.size(), rb.network.unknowns.size());
  for (std::size_t i = 0; i < ra.network.unknowns.size(); ++i)
    EXPECT_LT((1000.0 * ra.network.unknowns[i] - rb.network.unknowns[i]).norm(), 1e-9 * 1000.0);
  EXPECT_NEAR(rb.report.max_distance / ra.report.max_distance, 1000.0, 1e-6 * 1000.0);
  EXPECT_NEAR(rb.report.max_relative(), ra.report.max_relative(), 1e-9 * ra.report.max_relative());
}

TEST(FitPatches, fairness_keeps_sparse_patches_sane) {
  // Few points for many control points: densification and fairness keep the fit close and finite.
  const auto net = test::cube_network(3, true);
  const FitResult r = fit_patches(net.mesh, net.input, {.control_points = 10});
  for (const Vec3& c : r.network.unknowns) EXPECT_LT(c.norm(), 1.5);
  EXPECT_LT(r.report.max_relative(), 1e-2);
}

TEST(FitPatches, coons_and_harmonic_both_fit_gentle_patches) {
  const auto net = test::cube_network(16, true);
  const FitResult c = fit_patches(net.mesh, net.input, {.control_points = 8, .parametrization = Parametrization::coons});
  const FitResult h = fit_patches(net.mesh, net.input, {.control_points = 8, .parametrization = Parametrization::harmonic});
  EXPECT_EQ(c.report.flipped_faces, 0u);
  EXPECT_EQ(h.report.flipped_faces, 0u);
  EXPECT_LT(c.report.max_relative(), 1e-3);
  EXPECT_LT(h.report.max_relative(), 1e-3);
  EXPECT_LT(c.report.max_distance, 3 * h.report.max_distance);
  EXPECT_LT(h.report.max_distance, 3 * c.report.max_distance);
}

TEST(FitPatches, folded_initial_parameters_are_reported) {
  const auto net = test::open_box_patch(8);
  const FitResult c = fit_patches(net.mesh, net.input, {.control_points = 8, .parametrization = Parametrization::coons});
  const FitResult h = fit_patches(net.mesh, net.input, {.control_points = 8, .parametrization = Parametrization::harmonic});
  EXPECT_GT(c.report.flipped_faces, 0u);
  EXPECT_EQ(c.report.patches[0].flipped_faces, c.report.flipped_faces);
  EXPECT_EQ(h.report.flipped_faces, 0u);
}

TEST(FitPatches, progress_is_reported_in_order_and_changes_nothing) {
  const auto net = test::cube_network(8, true);
  FitOptions options{.control_points = 6};
  const FitResult plain = fit_patches(net.mesh, net.input, options);
  std::vector<double> seen;
  options.progress = [&seen](double f) { seen.push_back(f); };
  const FitResult watched = fit_patches(net.mesh, net.input, options);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front(), 0.0);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_GE(seen[i], 0.0);
    EXPECT_LE(seen[i], 1.0);
    if (i > 0) {
      EXPECT_GT(seen[i], seen[i - 1]);
    }
  }
  // The first solve, then each correction tried (the last one tried may have been rejected).
  EXPECT_GE(seen.size(), static_cast<std::size_t>(plain.report.corrections) + 1);
  EXPECT_TRUE(plain.network.unknowns == watched.network.unknowns);
}

TEST(FitPatches, same_result_for_any_thread_count) {
  // The cube's patches, and one patch large enough for the harmonic map's parallel matrix rows,
  // multigrid set-up and column solves (more than one chunk of each).
  const auto cube = test::cube_network(16, true);
  const auto grid = test::grid_network(150, 150, 1, 1, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
  for (const auto* net : {&cube, &grid})
    for (const Parametrization method : {Parametrization::coons, Parametrization::harmonic}) {
      const FitOptions options{.control_points = 8, .parametrization = method, .max_corrections = 2};
      std::vector<Vec3> reference;
      for (const int threads : {1, 2, 4}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
        const FitResult r = fit_patches(net->mesh, net->input, options);
        if (reference.empty()) {
          reference = r.network.unknowns;
          continue;
        }
        ASSERT_EQ(r.network.unknowns.size(), reference.size());
        for (std::size_t i = 0; i < reference.size(); ++i)
          EXPECT_TRUE(r.network.unknowns[i] == reference[i]) << parametrization_name(method) << ", " << threads << " threads, unknown " << i;
      }
    }
}

TEST(FitPatches, c0_gap_is_exactly_zero_on_open_and_closed_networks) {
  const auto open = test::grid_network(18, 12, 3, 2, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
  const auto closed = test::cube_network(10, true);
  for (const auto* net : {&open, &closed})
    for (const Parametrization method : {Parametrization::coons, Parametrization::harmonic}) {
      const FitResult r = fit_patches(net->mesh, net->input, {.control_points = 6, .parametrization = method});
      EXPECT_EQ(r.report.c0_gap, 0.0) << parametrization_name(method);
      // The surfaces themselves, evaluated on both sides of each shared curve, differ by rounding at most.
      for (std::size_t c = 0; c < net->input.n_curves(); ++c) {
        std::vector<std::pair<std::size_t, int>> sides;
        for (std::size_t p = 0; p < net->input.n_patches(); ++p)
          for (int k = 0; k < 4; ++k)
            if (net->input.patch_sides[p][static_cast<std::size_t>(k)].curve.index() == c) sides.push_back({p, k});
        if (sides.size() != 2) continue;
        for (int i = 0; i <= 20; ++i) {
          const double t = i / 20.0;
          Vec3 x[2];
          for (int s = 0; s < 2; ++s) {
            const auto [p, k] = sides[static_cast<std::size_t>(s)];
            const bool forward = net->input.patch_sides[p][static_cast<std::size_t>(k)].forward;
            const Vec2 uv = side_to_square(k, forward ? t : 1 - t);
            x[s] = r.network.patches[p].evaluate(uv.x(), uv.y());
          }
          EXPECT_LE((x[0] - x[1]).norm(), 4e-16 * r.report.diagonal) << "curve " << c << " t " << t;
        }
      }
    }
}

TEST(FitPatches, automatic_parametrization_is_coons_unless_it_folds) {
  // Given gentle patches, auto keeps the paper's Coons parameters
  const auto sphere = test::cube_network(12, true);
  const FitResult gentle = fit_patches(sphere.mesh, sphere.input, {.control_points = 7, .parametrization = Parametrization::automatic});
  const FitResult coons = fit_patches(sphere.mesh, sphere.input, {.control_points = 7, .parametrization = Parametrization::coons});
  EXPECT_EQ(gentle.report.parametrization, Parametrization::automatic);
  EXPECT_EQ(gentle.report.harmonic_fallbacks, 0u);
  for (const auto& p : gentle.report.patches) {
    EXPECT_EQ(p.parametrization, Parametrization::coons);
    EXPECT_EQ(p.coons_flipped_faces, 0u);
  }
  EXPECT_EQ(gentle.network.unknowns, coons.network.unknowns);
  // Given a patch on which Coons folds, auto falls back to the harmonic map and says why
  const auto box = test::open_box_patch(8);
  const FitResult folded = fit_patches(box.mesh, box.input, {.control_points = 8, .parametrization = Parametrization::automatic});
  const FitResult harmonic = fit_patches(box.mesh, box.input, {.control_points = 8, .parametrization = Parametrization::harmonic});
  EXPECT_EQ(folded.report.harmonic_fallbacks, 1u);
  EXPECT_EQ(folded.report.patches[0].parametrization, Parametrization::harmonic);
  EXPECT_GT(folded.report.patches[0].coons_flipped_faces, 0u);
  EXPECT_EQ(folded.report.flipped_faces, 0u);
  EXPECT_EQ(folded.network.unknowns, harmonic.network.unknowns);
  EXPECT_EQ(harmonic.report.patches[0].coons_flipped_faces, 0u) << "harmonic alone never tries Coons";
}

TEST(FitPatches, parametrization_names_round_trip) {
  for (const Parametrization m : {Parametrization::coons, Parametrization::harmonic, Parametrization::automatic})
    EXPECT_EQ(parse_parametrization(parametrization_name(m)), m);
  EXPECT_STREQ(parametrization_name(Parametrization::automatic), "auto");
  EXPECT_FALSE(parse_parametrization("automatic").has_value());
  EXPECT_FALSE(parse_parametrization("").has_value());
}

TEST(FitPatches, sphere_error_converges_at_about_fourth_order) {
  // Given a fine sphere mesh (vertices on the sphere) as 6 quads, fitted without fairness and with
  // parameter correction run close to convergence, C0 (the paper's fit; G1 converges at about
  // second order here: next to its valence-3 corners the conditions take freedom, continuity.h)
  const auto net = test::cube_network(40, true);
  std::vector<double> h, e;
  for (const int n : {7, 10, 14}) {
    const FitResult r = fit_patches(net.mesh, net.input, {.control_points = n, .smoothing = 0.0, .max_corrections = 40, .min_improvement = 1e-4,
                                                                     .continuity = Continuity::c0});
    h.push_back(1.0 / (n - 3));  // knot spacing
    e.push_back(r.report.rms_distance);
  }
  // Then the RMS error falls like h^4 (cubic splines), give or take the corners where three patches meet
  for (std::size_t i = 1; i < e.size(); ++i) {
    const double order = std::log(e[i - 1] / e[i]) / std::log(h[i - 1] / h[i]);
    EXPECT_GT(order, 3.0) << "errors " << e[i - 1] << " -> " << e[i];
    EXPECT_LT(order, 5.0) << "errors " << e[i - 1] << " -> " << e[i];
  }
}

TEST(FitPatches, same_result_for_any_thread_count_with_a_patch_assembled_in_chunks) {
  // One patch of 81^2 = 6561 points: its normal equations are summed over more than one chunk.
  const auto net = test::grid_network(80, 80, 1, 1, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
  std::vector<Vec3> reference;
  double reference_rms = 0;
  for (const int threads : {1, 2, 3}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const FitResult r = fit_patches(net.mesh, net.input, {.control_points = 10});
    if (reference.empty()) {
      reference = r.network.unknowns;
      reference_rms = r.report.rms_distance;
      continue;
    }
    EXPECT_TRUE(r.network.unknowns == reference) << threads << " threads";
    EXPECT_EQ(r.report.rms_distance, reference_rms) << threads << " threads";
  }
}

// The curves of patch `p` with the control points `fit` gave them.
FixedCurves curves_of_patch(const FitInput& input, const PatchNetwork& fit, std::size_t p) {
  FixedCurves fixed;
  fixed.control_points.resize(input.n_curves());
  for (const PatchSide& s : input.patch_sides[p]) fixed.control_points[s.curve.index()] = fit.curve(s.curve.index()).control_points();
  return fixed;
}

TEST(FitPatches, fixed_curves_keep_their_control_points_bitwise_and_the_rest_is_fitted) {
  // Given a 2 x 2 grid network fitted whole,
  const auto net = test::grid_network(24, 24, 2, 2, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
  const FitOptions options{.control_points = 6};
  const FitResult full = fit_patches(net.mesh, net.input, options);
  // when it is fitted again with the 4 curves of patch 0 held at the full fit's control points,
  const FixedCurves fixed = curves_of_patch(net.input, full.network, 0);
  const FitResult part = fit_patches(net.mesh, net.input, options, fixed);
  // then those curves' control points are bitwise the given ones, in the network and in every patch,
  for (std::size_t c = 0; c < net.input.n_curves(); ++c) {
    if (fixed.control_points[c].empty()) continue;
    EXPECT_EQ(part.network.curve(c).control_points(), fixed.control_points[c]) << "curve " << c;
  }
  for (std::size_t p = 0; p < net.input.n_patches(); ++p)
    for (int k = 0; k < 4; ++k) {
      const PatchSide& s = net.input.patch_sides[p][static_cast<std::size_t>(k)];
      const auto& given = fixed.control_points[s.curve.index()];
      for (int i = 0; i < 6 && !given.empty(); ++i)
        EXPECT_EQ(side_point(part.network.patches[p], k, i), given[static_cast<std::size_t>(s.forward ? i : 5 - i)]);
    }
  // the other unknowns are fitted (they moved from the full fit's, by rounding and the parameter
  // corrections' different path, but not far), the network is C0 and the error comparable.
  double moved = 0;
  for (std::size_t g = 0; g < part.network.unknowns.size(); ++g) moved = std::max(moved, (part.network.unknowns[g] - full.network.unknowns[g]).norm());
  EXPECT_LT(moved, 1e-3);
  EXPECT_EQ(part.report.c0_gap, 0.0);
  EXPECT_LT(part.report.max_distance, 1.2 * full.report.max_distance);
  EXPECT_LT(part.report.rms_distance, 1.2 * full.report.rms_distance);
  EXPECT_EQ(part.report.n_points, full.report.n_points) << "points on fixed curves count in the report";
}

TEST(FitPatches, same_result_with_fixed_curves_for_any_thread_count) {
  const auto net = test::cube_network(12, true);
  const FitOptions options{.control_points = 7};
  const FixedCurves fixed = curves_of_patch(net.input, fit_patches(net.mesh, net.input, options).network, 2);
  std::vector<Vec3> reference;
  for (const int threads : {1, 2, 4}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const FitResult r = fit_patches(net.mesh, net.input, options, fixed);
    if (reference.empty()) {
      reference = r.network.unknowns;
      continue;
    }
    EXPECT_EQ(r.network.unknowns, reference) << threads << " threads";
  }
}

TEST(FitPatches, fixed_curves_of_another_size_or_with_a_tolerance_are_refused) {
  const auto net = test::grid_network(12, 12, 2, 2, [](double x, double y) { return 0.1 * x * y; });
  const FitResult full = fit_patches(net.mesh, net.input, {.control_points = 5});
  FixedCurves fixed = curves_of_patch(net.input, full.network, 0);
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.control_points = 6}, fixed), InvalidInputError);
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.control_points = 5, .tolerance = 1e-3}, fixed), InvalidInputError);
  FixedCurves shorter = fixed;
  for (auto& c : shorter.control_points)
    if (!c.empty()) c.pop_back();
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.control_points = 5}, shorter), InvalidInputError);
  // Two fixed curves that disagree at their common corner.
  FixedCurves disagree = fixed;
  const CurveId first = net.input.patch_sides[0][0].curve;
  const bool forward = net.input.patch_sides[0][0].forward;
  auto& cps = disagree.control_points[first.index()];
  (forward ? cps.back() : cps.front()).z() += 1e-9;  // side 0's end: side 1's start
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.control_points = 5}, disagree), InvalidInputError);
  FixedCurves nan = fixed;
  nan.control_points[first.index()][2].x() = std::nan("");
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.control_points = 5}, nan), InvalidInputError);
  FixedCurves too_many = fixed;
  too_many.control_points.resize(net.input.n_curves() + 1);
  too_many.control_points.back() = fixed.control_points[first.index()];
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.control_points = 5}, too_many), InvalidInputError);
  // The right size is accepted.
  EXPECT_NO_THROW(fit_patches(net.mesh, net.input, {.control_points = 5}, fixed));
}

TEST(FitPatches, a_patch_with_every_curve_fixed_still_fits_its_interior) {
  // Given one patch over a height field, its 4 curves fixed at a full fit's control points,
  const auto net = test::grid_network(16, 16, 1, 1, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
  for (const int n : {6, 26}) {  // condensed, and the interior in the sparse system
    SCOPED_TRACE(n);
    const FitOptions options{.control_points = n, .smoothing = 1e-3};
    const FitResult full = fit_patches(net.mesh, net.input, options);
    const FitResult part = fit_patches(net.mesh, net.input, options, curves_of_patch(net.input, full.network, 0));
    // then the interior is fitted as well as in the full fit (the heights reach 0.3).
    EXPECT_LT(part.report.max_distance, 1.2 * full.report.max_distance);
    EXPECT_LT(part.report.max_distance, 0.01);
    EXPECT_EQ(part.report.c0_gap, 0.0);
  }
}

TEST(FitPatches, per_patch_and_per_curve_reports_add_up_to_the_totals) {
  const auto net = test::grid_network(18, 12, 3, 2, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
  const FitResult r = fit_patches(net.mesh, net.input, {.control_points = 5});
  // Every point once: inner points of the patches, curve points, and each corner.
  std::size_t count = 0;
  double max = 0, sum2 = 0;
  for (const PatchFitReport& p : r.report.patches) {
    count += p.n_inner_points, max = std::max(max, p.inner_max_distance);
    sum2 += p.inner_rms_distance * p.inner_rms_distance * static_cast<double>(p.n_inner_points);
  }
  std::map<std::int32_t, double> corners;
  for (std::size_t c = 0; c < r.report.curves.size(); ++c) {
    const CurveFitReport& cr = r.report.curves[c];
    count += cr.n_points, max = std::max(max, cr.max_distance);
    sum2 += cr.rms_distance * cr.rms_distance * static_cast<double>(cr.n_points);
    corners[net.input.curve_vertices[c].front().value()] = cr.start_distance;
    corners[net.input.curve_vertices[c].back().value()] = cr.end_distance;
  }
  for (const auto& [v, d] : corners) ++count, max = std::max(max, d), sum2 += d * d;
  EXPECT_EQ(count, r.report.n_points);
  EXPECT_EQ(max, r.report.max_distance);
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(count)), r.report.rms_distance, 1e-12 * r.report.rms_distance);
  // A patch's points: inside, and on its 4 sides with its 4 corners.
  for (std::size_t p = 0; p < net.input.n_patches(); ++p) {
    std::size_t on = r.report.patches[p].n_inner_points + 4;
    for (const PatchSide& s : net.input.patch_sides[p]) on += r.report.curves[s.curve.index()].n_points;
    EXPECT_EQ(r.report.patches[p].n_points, on);
    EXPECT_GE(r.report.patches[p].max_distance, r.report.patches[p].inner_max_distance);
  }
}

TEST(FitPatches, invalid_options_and_inputs_are_refused) {
  const auto net = test::grid_network(4, 4, 2, 2);
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.control_points = 3}), InvalidInputError);
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.smoothing = -1}), InvalidInputError);
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.smoothing = 1e308}), InvalidInputError);
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.relaxation = 0.9}), InvalidInputError);
  EXPECT_THROW(fit_patches(net.mesh, net.input, {.relaxation = 2.1}), InvalidInputError);
  FitInput broken = net.input;
  std::swap(broken.patch_sides[0][0], broken.patch_sides[0][1]);
  EXPECT_THROW(fit_patches(net.mesh, broken, {}), InvalidInputError);
}

}  // namespace
}  // namespace meshfit
