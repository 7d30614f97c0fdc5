// Surface -> mesh (deviation.h): the fitted surfaces sampled against the mesh. A bulge made by hand
// is measured where and as high as it is; on a smooth fit the measure agrees with the independent
// checker's (support/cad_checker.h, OpenCASCADE's reading of the written STEP file).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fit_test_meshes.h"
#include "meshfit/export/export_network.h"
#include "meshfit/fit/deviation.h"
#include "meshfit/fit/fit_patches.h"
#include "support/cad_checker.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

FitResult fit(const test::TestNetwork& t, int n) {
  FitOptions o;
  o.control_points = n;
  return fit_patches(t.mesh, t.input, o);
}

TEST(SurfaceToMesh, a_bulge_raised_on_one_patch_is_measured_there_at_its_height) {
  // Given a flat grid fitted by two patches of 10 x 10 control points (a plane, exactly),
  const test::TestNetwork t = test::grid_network(20, 10, 2, 1);
  FitResult r = fit(t, 10);
  const SurfaceToMesh flat = surface_to_mesh(t.mesh, r.network);
  EXPECT_LT(flat.max, 1e-9);
  ASSERT_EQ(flat.patch_max.size(), 2u);
  EXPECT_EQ(flat.samples, 2u * 29 * 29);  // 7 knot spans of 4 samples, and the end, each way
  // when one inner control point of patch 1 is raised by h,
  const double h = 0.05;
  const BSplineSurface& s = r.network.patches[1];
  std::vector<Vec3> raised = s.control_points();
  raised[static_cast<std::size_t>(4 * s.n_v() + 4)].z() += h;
  r.network.patches[1] = BSplineSurface::clamped_uniform(3, s.n_u(), s.n_v(), raised);
  // then the surface rises above the plane by h times the peak of that control point's basis
  // functions, (2/3)^2 (a uniform cubic B-spline peaks at 2/3, at a knot, which is sampled),
  // on patch 1 only.
  const SurfaceToMesh bulge = surface_to_mesh(t.mesh, r.network);
  EXPECT_NEAR(bulge.max, 4.0 / 9.0 * h, 1e-9);
  EXPECT_EQ(bulge.worst_patch, 1u);
  EXPECT_NEAR(bulge.worst_point.z(), 4.0 / 9.0 * h, 1e-9);
  EXPECT_LT(bulge.patch_max[0], 1e-9);
  EXPECT_NEAR(bulge.patch_max[1], bulge.max, 0);
  EXPECT_GT(bulge.rms, 0);
  EXPECT_LT(bulge.rms, bulge.max);
  // while every mesh vertex is still close to the surfaces (the bulge is between them).
  const std::vector<double> d = vertex_deviation(t.mesh, t.input, r.network);
  EXPECT_LT(*std::max_element(d.begin(), d.end()), bulge.max);
}

TEST(SurfaceToMesh, on_a_smooth_fit_it_agrees_with_the_independent_checker) {
  const auto height = [](double x, double y) { return 0.25 * std::sin(std::numbers::pi * x) * std::cos(2.0 * y) + 0.1 * x * y; };
  const test::TestNetwork t = test::grid_network(12, 12, 2, 2, height);
  const FitResult r = fit(t, 6);
  const SurfaceToMesh ours = surface_to_mesh(t.mesh, r.network);
  test::TempDir dir;
  const auto path = dir / "fit.step";
  export_network({path}, r.network, t.input.patch_sides);
  const test::CadCheck theirs = test::check_cad_file(path, test::check_mesh(t.mesh));
  const double diagonal = t.mesh.bounding_box().diagonal();
  ASSERT_GT(theirs.surface_to_mesh_max, 0);
  EXPECT_NEAR(ours.max / diagonal, theirs.surface_to_mesh_max, 0.3 * theirs.surface_to_mesh_max);
  EXPECT_NEAR(ours.rms / diagonal, theirs.surface_to_mesh_rms, 0.3 * theirs.surface_to_mesh_rms);
}

}  // namespace
}  // namespace meshfit
