// Tangent continuity of fitted networks (continuity.h): the fitter's own measure and the written
// STEP file's, read back by OpenCASCADE (support/cad_checker.h), on smooth surfaces made here and
// on a crease.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fit_test_meshes.h"
#include "meshfit/export/export_network.h"
#include "meshfit/fit/continuity.h"
#include "meshfit/fit/deviation.h"
#include "meshfit/fit/fit_patches.h"
#include "support/cad_checker.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

FitResult fit(const test::TestNetwork& t, Continuity continuity, int n = 8) {
  FitOptions o;
  o.control_points = n;
  o.continuity = continuity;
  return fit_patches(t.mesh, t.input, o);
}

double max_deviation(const test::TestNetwork& t, const FitResult& r) {
  const std::vector<double> d = vertex_deviation(t.mesh, t.input, r.network);
  return *std::max_element(d.begin(), d.end());
}

//! The written STEP file as the independent checker measures it.
test::CadCheck read_back(const test::TestNetwork& t, const FitResult& r) {
  test::TempDir dir;
  const auto path = dir / "fit.step";
  export_network({path}, r.network, t.input.patch_sides);
  return test::check_cad_file(path, test::check_mesh(t.mesh));
}

double height(double x, double y) { return 0.25 * std::sin(std::numbers::pi * x) * std::cos(2.0 * y) + 0.1 * x * y; }

TEST(Continuity, curves_of_a_smooth_mesh_are_smooth_and_a_fold_is_a_crease) {
  const test::TestNetwork smooth = test::cube_network(8, true);
  for (const CurveClass& c : classify_curves(smooth.mesh, smooth.input, 45)) {
    EXPECT_EQ(c.sides, 2u);
    EXPECT_FALSE(c.crease);
    EXPECT_LT(c.dihedral, 20.0);
  }
  // z = |x - 1/2| / 2: the faces' normals differ by 2 atan(1/2) = 53.1 degrees across x = 1/2.
  const test::TestNetwork fold = test::grid_network(12, 12, 2, 1, [](double x, double) { return 0.5 * std::abs(x - 0.5); });
  std::size_t creases = 0;
  for (const CurveClass& c : classify_curves(fold.mesh, fold.input, 45)) {
    if (c.sides != 2) continue;
    ++creases;
    EXPECT_TRUE(c.crease);
    EXPECT_NEAR(c.dihedral, 2.0 * std::atan(0.5) * 180.0 / std::numbers::pi, 1e-9);
  }
  EXPECT_EQ(creases, 1u);
  for (const CurveClass& c : classify_curves(fold.mesh, fold.input, 60)) EXPECT_FALSE(c.crease);
}

// A height field over a 3 x 3 grid of patches: every inner corner has valence 4, so G1 is C1 there
// and the conditions hold exactly.
TEST(Continuity, g1_height_field_is_tangent_continuous_in_the_report_and_the_step_file) {
  const test::TestNetwork t = test::grid_network(30, 30, 3, 3, height);
  const FitResult c0 = fit(t, Continuity::c0), g1 = fit(t, Continuity::g1);
  EXPECT_EQ(g1.report.continuity.g1_curves, 12u);
  EXPECT_EQ(c0.report.continuity.g1_curves, 0u);
  EXPECT_EQ(g1.report.continuity.smooth_curves, 12u);
  EXPECT_GT(c0.report.continuity.smooth_max, 0.5);
  EXPECT_LT(g1.report.continuity.smooth_max, 0.01);
  EXPECT_EQ(g1.report.c0_gap, 0.0);
  EXPECT_LE(max_deviation(t, g1), 1.2 * max_deviation(t, c0));
  const test::CadCheck step = read_back(t, g1);
  EXPECT_LT(step.seam_angle_max, 0.01) << step.summary();
  EXPECT_LE(step.surface_to_mesh_max, 2.0 * step.mesh_to_surface_max) << step.summary();
  EXPECT_GT(read_back(t, c0).seam_angle_max, 0.5);
}

// The sphere as a cube's six patches: eight corners of valence 3. G1 at the corners and from the
// first interior knot on; between them (the first and last of the five knot spans of every curve)
// the normals differ by up to about a degree (continuity.h). This symmetric C0 fit is smooth
// already (median 0.6, max 0.8 degrees): G1 takes the median to zero, not the maximum.
TEST(Continuity, g1_sphere_with_valence_3_corners_in_the_report_and_the_step_file) {
  const test::TestNetwork t = test::cube_network(16, true);
  const FitResult c0 = fit(t, Continuity::c0), g1 = fit(t, Continuity::g1);
  const ContinuityReport& r = g1.report.continuity;
  EXPECT_EQ(r.g1_curves, 12u);
  EXPECT_LT(r.smooth_median, 1e-3);
  EXPECT_LT(r.smooth_p95, 1.2);
  EXPECT_LT(r.smooth_max, 1.2);
  EXPECT_GT(c0.report.continuity.smooth_median, 100.0 * r.smooth_median);
  EXPECT_LE(max_deviation(t, g1), 1.2 * max_deviation(t, c0));
  const test::CadCheck step = read_back(t, g1), step_c0 = read_back(t, c0);
  EXPECT_LT(step.seam_angle_median, 1e-3) << step.summary();
  EXPECT_LT(step.seam_angle_p95, 1.2) << step.summary();
  EXPECT_LT(step.seam_angle_max, 1.2) << step.summary();
  EXPECT_GT(step_c0.seam_angle_median, 100.0 * step.seam_angle_median) << step_c0.summary();
  // Surface -> mesh is the mesh's own faceting here (the surfaces lie on the sphere, the flat
  // triangles inside it): G1 must not add to it.
  EXPECT_LE(step.surface_to_mesh_max, 1.2 * step_c0.surface_to_mesh_max) << step.summary() << "\n" << step_c0.summary();
}

// A crease stays C0: its normal jump is the mesh's dihedral angle, and the smooth curves beside it
// are G1.
TEST(Continuity, a_crease_keeps_its_angle) {
  const test::TestNetwork t = test::grid_network(24, 24, 2, 2, [](double x, double y) { return 0.5 * std::abs(x - 0.5) + 0.1 * y * y; });
  const FitResult g1 = fit(t, Continuity::g1);
  const ContinuityReport& r = g1.report.continuity;
  EXPECT_EQ(r.crease_curves, 2u);
  EXPECT_EQ(r.smooth_curves, 2u);
  EXPECT_LT(r.crease_max_difference, 5.0);
  EXPECT_LT(r.smooth_max, 0.5);
}

// A plane satisfies every condition: G1 fits it exactly, up to the rounding its weight costs.
TEST(Continuity, g1_fits_a_plane) {
  const test::TestNetwork t = test::grid_network(12, 12, 2, 2);
  const FitResult g1 = fit(t, Continuity::g1, 5);
  EXPECT_LT(g1.report.max_distance, 1e-9);
  EXPECT_LT(g1.report.continuity.smooth_max, 1e-6);
}

TEST(Continuity, the_default_is_g1_and_c0_is_the_fit_without_conditions) {
  EXPECT_EQ(FitOptions{}.continuity, Continuity::g1);
  const test::TestNetwork t = test::cube_network(8, true);
  const FitResult c0 = fit(t, Continuity::c0);
  EXPECT_EQ(c0.report.continuity.continuity, Continuity::c0);
  EXPECT_EQ(c0.network.map.boundary_rows, 1);
  EXPECT_EQ(fit(t, Continuity::g1).network.map.boundary_rows, 2);
}

}  // namespace
}  // namespace meshfit
