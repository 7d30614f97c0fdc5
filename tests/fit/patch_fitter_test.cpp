#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numeric>
#include <random>

#include <Eigen/Dense>

#include "fit_test_meshes.h"
#include "meshfit/core/error.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/fit/patch_fitter.h"
#include "meshfit/spline/basis.h"
#include "meshfit/spline/knot_vector.h"

namespace meshfit {
namespace {

TEST(PatchFitter, shared_sides_map_to_the_same_unknowns) {
  const auto net = test::cube_network(4, true);
  const int n = 7;
  const ControlPointMap map = number_control_points(net.input, n, 3);
  // Every unknown is used, and corners + curve interiors + patch interiors account for all of them.
  EXPECT_EQ(map.n_unknowns, map.n_corners + 12 * static_cast<std::size_t>(n - 2) + 6 * static_cast<std::size_t>((n - 2) * (n - 2)));
  std::vector<int> uses(map.n_unknowns, 0);
  for (const auto& local : map.patch)
    for (const auto g : local) {
      ASSERT_GE(g, 0);
      ++uses[static_cast<std::size_t>(g)];
    }
  for (const int u : uses) EXPECT_GE(u, 1);
  // Side k of patch p holds its curve's unknowns in its own direction.
  for (std::size_t p = 0; p < net.input.n_patches(); ++p)
    for (int k = 0; k < 4; ++k) {
      const PatchSide& s = net.input.patch_sides[p][static_cast<std::size_t>(k)];
      for (int i = 0; i < n; ++i)
        EXPECT_EQ(map.patch[p][static_cast<std::size_t>(side_control_point(k, i, n))],
                  map.curve[s.curve.index()][static_cast<std::size_t>(s.forward ? i : n - 1 - i)]);
    }
}

TEST(PatchFitter, gram_matrices_follow_partition_of_unity) {
  for (const int n : {4, 7, 12}) {
    const auto g = basis_gram_matrices(3, n);
    double sum0 = 0, sum1 = 0, sum2 = 0;
    for (int i = 0; i < n * n; ++i) sum0 += g[0][static_cast<std::size_t>(i)], sum1 += g[1][static_cast<std::size_t>(i)], sum2 += g[2][static_cast<std::size_t>(i)];
    // sum_i N_i = 1, so sum_ik integral N_i N_k = 1 and the derivatives' sums vanish.
    EXPECT_NEAR(sum0, 1.0, 1e-14);
    EXPECT_NEAR(sum1, 0.0, 1e-10 * n * n);
    EXPECT_NEAR(sum2, 0.0, 1e-8 * n * n * n * n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) EXPECT_EQ(g[1][static_cast<std::size_t>(i * n + k)], g[1][static_cast<std::size_t>(k * n + i)]);
  }
}

double cubic(double x, double y) { return 0.3 + x - 0.5 * y + 0.7 * x * x * y - 0.4 * y * y * y + 0.2 * x * y; }

// A height field of degree d in x and in y (x^d y^d included): what a degree-d spline reproduces.
double of_degree(int d, double x, double y) {
  return 0.3 + x - 0.5 * y + 0.7 * std::pow(x, d) * y - 0.4 * std::pow(y, d) + 0.2 * std::pow(x * y, d);
}

// Points of a 2x2 network of the height field with their exact parameters, fitted without fairness
// at the given degree: every patch is the height field to rounding.
void expect_height_field_reproduced(int degree, const std::function<double(double, double)>& height) {
  const auto net = test::grid_network(16, 16, 2, 2, height);
  const int n = degree + 3;
  std::vector<PatchParametrization> params;
  for (std::size_t p = 0; p < 4; ++p) params.push_back(parametrize_patch(net.mesh, net.input, p));
  // No densification: chord midpoints are not on the height field.
  FitPoints pts = make_fit_points(net.mesh, net.input, params, number_control_points(net.input, n, degree), 0.0);
  for (std::size_t p = 0; p < 4; ++p)
    for (std::size_t k = pts.patch_begin[p]; k < pts.patch_begin[p + 1]; ++k) {
      const Vec3& x = pts.patch_positions[k];
      pts.patch_uv[k] = Vec2(2 * x.x() - static_cast<double>(p % 2), 2 * x.y() - static_cast<double>(p / 2));
    }
  for (std::size_t c = 0; c < net.input.n_curves(); ++c) {
    const auto& chain = net.input.curve_vertices[c];
    const Vec3 a = net.mesh.position(chain.front()), b = net.mesh.position(chain.back());
    for (std::size_t k = pts.curve_begin[c]; k < pts.curve_begin[c + 1]; ++k)
      pts.curve_t[k] = (pts.curve_positions[k] - a).head<2>().norm() / (b - a).head<2>().norm();
  }
  PatchFitter fitter(number_control_points(net.input, n, degree), pts, 0.0);
  const std::vector<Vec3> x = fitter.solve(pts);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> r(0.0, 1.0);
  for (std::size_t p = 0; p < 4; ++p) {
    std::vector<Vec3> cps;
    for (const auto g : fitter.map().patch[p]) cps.push_back(x[static_cast<std::size_t>(g)]);
    const auto s = BSplineSurface::clamped_uniform(degree, n, n, cps);
    for (int i = 0; i < 50; ++i) {
      const double u = r(rng), v = r(rng);
      const double px = 0.5 * (u + static_cast<double>(p % 2)), py = 0.5 * (v + static_cast<double>(p / 2));
      EXPECT_LT((s.evaluate(u, v) - Vec3(px, py, height(px, py))).norm(), 1e-10) << "degree " << degree;
    }
  }
}

TEST(PatchFitter, cubic_height_field_is_reproduced_with_exact_parameters) {
  expect_height_field_reproduced(3, cubic);
}

TEST(PatchFitter, height_fields_of_other_degrees_are_reproduced_by_splines_of_that_degree) {
  // Degree 3 has its own assembly kernel (the degree a compile-time constant); these take the
  // general one.
  for (const int d : {2, 5}) expect_height_field_reproduced(d, [d](double x, double y) { return of_degree(d, x, y); });
}

// The normal equations of scattered, noisy points at arbitrary parameters (on span ends and the
// domain's edges too), against a dense least-squares solve built from the textbook basis: each
// point one row over the control points of its patch or curve. A cubic patch with many points per
// knot cell is assembled from moments of the centred local parameters (the 40 x 40 grid: 1,681
// points on 9 cells), in groups of consecutive points of one cell (the points also sorted by cell,
// so that most groups are full), one with few (12 x 12 on two patches of 16 cells) and the other
// degrees from products of basis values: all must give the same least-squares solution.
TEST(PatchFitter, normal_equations_of_scattered_points_match_a_dense_least_squares_solve) {
  struct Case {
    int degree, grid, patches_u, n;
    bool by_cell = false;
  };
  for (const auto [degree, grid, patches_u, n, by_cell] :
       {Case{3, 40, 1, 6}, Case{3, 40, 1, 6, true}, Case{3, 12, 2, 7}, Case{2, 12, 2, 7}, Case{4, 12, 2, 7}}) {
    const auto net = test::grid_network(grid, grid, patches_u, 1);
    std::vector<PatchParametrization> params;
    for (std::size_t p = 0; p < net.input.n_patches(); ++p) params.push_back(parametrize_patch(net.mesh, net.input, p));
    FitPoints pts = make_fit_points(net.mesh, net.input, params, number_control_points(net.input, n, degree), 0.0);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0), noise(-0.05, 0.05);
    const double special[] = {0.0, 1.0, 0.25, 0.5, 0.75};  // the domain's edges, and knots of some of the cases
    for (std::size_t k = 0; k < pts.patch_uv.size(); ++k) {
      const double u = k < 25 ? special[k % 5] : unit(rng), v = k < 25 ? special[k / 5] : unit(rng);
      pts.patch_uv[k] = Vec2(u, v);
      pts.patch_positions[k] += Vec3(noise(rng), noise(rng), noise(rng));
    }
    for (std::size_t k = 0; k < pts.curve_t.size(); ++k)
      if (!pts.curve_fixed[k]) pts.curve_t[k] = unit(rng), pts.curve_positions[k] += Vec3(noise(rng), noise(rng), noise(rng));
    if (by_cell) {
      // The one patch's points in order of their knot cell (3 x 3), ties in the random order.
      std::vector<std::size_t> order(pts.patch_uv.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      const auto cell = [&](std::size_t k) {
        return std::min(2, static_cast<int>(3 * pts.patch_uv[k].x())) * 3 + std::min(2, static_cast<int>(3 * pts.patch_uv[k].y()));
      };
      std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return cell(i) < cell(j); });
      const std::vector<Vec2> uv = pts.patch_uv;
      const std::vector<Vec3> positions = pts.patch_positions;
      for (std::size_t k = 0; k < order.size(); ++k) pts.patch_uv[k] = uv[order[k]], pts.patch_positions[k] = positions[order[k]];
    }
    const ControlPointMap map = number_control_points(net.input, n, degree);
    PatchFitter fitter(map, pts, 0.0);
    const std::vector<Vec3> x = fitter.solve(pts);

    const std::vector<double> knots = clamped_uniform_knots(degree, n);
    std::vector<double> bu(static_cast<std::size_t>(degree + 1)), bv(bu.size());
    const auto rows = static_cast<Eigen::Index>(pts.size()), cols = static_cast<Eigen::Index>(map.n_unknowns);
    Eigen::MatrixXd design = Eigen::MatrixXd::Zero(rows, cols);
    Eigen::MatrixX3d target(rows, 3);
    Eigen::Index row = 0;
    for (std::size_t p = 0; p < net.input.n_patches(); ++p)
      for (std::size_t k = pts.patch_begin[p]; k < pts.patch_begin[p + 1]; ++k, ++row) {
        const double u = pts.patch_uv[k].x(), v = pts.patch_uv[k].y();
        const int su = find_span(knots, degree, u), sv = find_span(knots, degree, v);
        basis_functions(knots, degree, su, u, bu);
        basis_functions(knots, degree, sv, v, bv);
        for (int i = 0; i <= degree; ++i)
          for (int j = 0; j <= degree; ++j) {
            const int local = (su - degree + i) * n + (sv - degree + j);
            design(row, map.patch[p][static_cast<std::size_t>(local)]) += bu[static_cast<std::size_t>(i)] * bv[static_cast<std::size_t>(j)];
          }
        target.row(row) = pts.patch_positions[k].transpose();
      }
    for (std::size_t c = 0; c < net.input.n_curves(); ++c)
      for (std::size_t k = pts.curve_begin[c]; k < pts.curve_begin[c + 1]; ++k, ++row) {
        const double t = pts.curve_t[k];
        const int s = find_span(knots, degree, t);
        basis_functions(knots, degree, s, t, bu);
        for (int i = 0; i <= degree; ++i) design(row, map.curve[c][static_cast<std::size_t>(s - degree + i)]) += bu[static_cast<std::size_t>(i)];
        target.row(row) = pts.curve_positions[k].transpose();
      }
    ASSERT_EQ(row, rows);
    const Eigen::MatrixX3d reference = design.colPivHouseholderQr().solve(target);
    double largest = 0;
    for (Eigen::Index g = 0; g < cols; ++g) {
      EXPECT_LT((x[static_cast<std::size_t>(g)] - reference.row(g).transpose()).norm(), 1e-9) << "degree " << degree << ", unknown " << g;
      largest = std::max(largest, reference.row(g).norm());
    }
    EXPECT_GT(largest, 0.5);  // the reference is not trivially zero
  }
}

TEST(PatchFitter, too_few_points_without_smoothing_is_a_solver_error) {
  const auto net = test::grid_network(2, 2, 1, 1);
  std::vector<PatchParametrization> params{parametrize_patch(net.mesh, net.input, 0)};
  const int n = 12;
  FitPoints pts = make_fit_points(net.mesh, net.input, params, number_control_points(net.input, n, 3), 0.0);
  PatchFitter fitter(number_control_points(net.input, n, 3), pts, 0.0);
  EXPECT_THROW(fitter.solve(pts), SolverError);
  // With fairness the same data gives a finite answer.
  PatchFitter fair(number_control_points(net.input, n, 3), pts, 1e-3);
  for (const Vec3& c : fair.solve(pts)) EXPECT_TRUE(c.allFinite());
}

}  // namespace
}  // namespace meshfit
