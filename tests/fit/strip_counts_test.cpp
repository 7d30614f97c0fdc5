// Control point counts per strip of a quad layout: the strips, a network with different counts
// that stays exactly C0 and G1 where its neighbours agree, and the tolerance refining only the
// strips of the patches that miss it.

#include <cmath>

#include <gtest/gtest.h>

#include "fit_test_meshes.h"
#include "meshfit/core/error.h"
#include "meshfit/export/network_json.h"
#include "meshfit/fit/control_point_map.h"
#include "meshfit/fit/fit_patches.h"

namespace meshfit {
namespace {

// A bump centred in the corner patch (0, 0) of a 3 x 3 grid of patches over [0,1]^2, its tail
// reaching into the patches next to it; flat in the far corner.
double corner_bump(double x, double y) {
  const double dx = x - 1.0 / 6, dy = y - 1.0 / 6;
  return 0.08 * std::exp(-(dx * dx + dy * dy) / 0.004);
}

TEST(CurveStrips, a_grid_of_patches_has_a_strip_per_row_and_per_column) {
  const auto net = test::grid_network(12, 8, 3, 2);
  const CurveStrips strips = curve_strips(net.input);
  EXPECT_EQ(strips.count, 5u);
  // Opposite sides of every patch are in one strip, neighbouring sides in two.
  for (const auto& sides : net.input.patch_sides) {
    EXPECT_EQ(strips.strip[sides[0].curve.index()], strips.strip[sides[2].curve.index()]);
    EXPECT_EQ(strips.strip[sides[1].curve.index()], strips.strip[sides[3].curve.index()]);
    EXPECT_NE(strips.strip[sides[0].curve.index()], strips.strip[sides[1].curve.index()]);
  }
}

TEST(CurveStrips, counts_per_strip_give_each_patch_its_size_and_shared_curves_one_set_of_unknowns) {
  const auto net = test::grid_network(12, 8, 3, 2);
  const CurveStrips strips = curve_strips(net.input);
  std::vector<int> counts(strips.count);
  for (std::size_t s = 0; s < counts.size(); ++s) counts[s] = 4 + static_cast<int>(s);
  const ControlPointMap map = number_control_points(net.input, strips, counts, 3, 2);
  EXPECT_EQ(map.uniform_count(), 0);
  EXPECT_EQ(map.max_count(), 8);
  std::vector<int> seen(map.n_unknowns, 0);
  for (std::size_t p = 0; p < net.input.n_patches(); ++p) {
    const auto& sides = net.input.patch_sides[p];
    EXPECT_EQ(map.n_u(p), counts[static_cast<std::size_t>(strips.strip[sides[0].curve.index()])]);
    EXPECT_EQ(map.n_v(p), counts[static_cast<std::size_t>(strips.strip[sides[1].curve.index()])]);
    ASSERT_EQ(map.patch[p].size(), static_cast<std::size_t>(map.n_u(p) * map.n_v(p)));
    for (int side = 0; side < 4; ++side) {
      const auto& curve = map.curve[sides[static_cast<std::size_t>(side)].curve.index()];
      const int m = side_count(side, map.n_u(p), map.n_v(p));
      ASSERT_EQ(curve.size(), static_cast<std::size_t>(m));
      for (int k = 0; k < m; ++k)
        EXPECT_EQ(map.patch[p][static_cast<std::size_t>(side_control_point(side, k, map.n_u(p), map.n_v(p)))],
                  curve[static_cast<std::size_t>(sides[static_cast<std::size_t>(side)].forward ? k : m - 1 - k)]);
    }
    for (const std::int32_t g : map.patch[p]) ++seen[static_cast<std::size_t>(g)];
  }
  for (const int s : seen) EXPECT_GE(s, 1);  // every unknown is some patch's control point
}

TEST(FitPatches, strip_refinement_raises_only_the_strips_of_the_patches_that_miss_the_tolerance) {
  const auto net = test::grid_network(60, 60, 3, 3, corner_bump);
  const FitOptions base{.control_points = 4, .tolerance = 1e-3, .max_control_points = 24};
  FitOptions strips_options = base;
  strips_options.refinement = Refinement::strips;
  const FitResult strips = fit_patches(net.mesh, net.input, strips_options);
  FitOptions uniform_options = base;
  uniform_options.refinement = Refinement::uniform;
  const FitResult uniform = fit_patches(net.mesh, net.input, uniform_options);
  ASSERT_TRUE(uniform.report.tolerance_met);
  ASSERT_TRUE(strips.report.tolerance_met);
  EXPECT_LE(strips.report.data_max_distance, *strips.report.tolerance);
  EXPECT_TRUE(uniform.report.uniform);
  EXPECT_FALSE(strips.report.uniform);
  EXPECT_EQ(strips.report.strips, 6u);
  // The bump's patch gets the most control points in both directions; the corner patch across
  // from it is in none of the strips refined and keeps the first count.
  const ControlPointMap& map = strips.network.map;
  EXPECT_EQ(map.n_u(0), map.max_count());
  EXPECT_EQ(map.n_v(0), map.max_count());
  EXPECT_EQ(map.n_u(8), 4);
  EXPECT_EQ(map.n_v(8), 4);
  EXPECT_GT(map.max_count(), 4);
  EXPECT_LT(2 * strips.report.n_unknowns, uniform.report.n_unknowns);  // 400 against 1,156
  // Exactly C0 with different counts on the two sides of a curve, and G1 held across the smooth curves.
  EXPECT_EQ(strips.report.c0_gap, 0.0);
  EXPECT_GT(strips.report.continuity.smooth_curves, 0u);
  EXPECT_LT(strips.report.continuity.smooth_max, 0.5);
}

TEST(NetworkJson, a_network_with_a_count_per_strip_reads_back_exactly) {
  const auto net = test::grid_network(60, 60, 3, 3, corner_bump);
  FitOptions options{.control_points = 4, .tolerance = 1e-3, .max_control_points = 24};
  options.refinement = Refinement::strips;
  const FitResult r = fit_patches(net.mesh, net.input, options);
  ASSERT_FALSE(r.report.uniform);
  const nlohmann::json j = network_to_json(r.network, net.input.patch_sides);
  EXPECT_FALSE(j.contains("control_points_per_side"));
  const NetworkDocument doc = network_from_json(j, "test");
  ASSERT_EQ(doc.network.patches.size(), r.network.patches.size());
  for (std::size_t p = 0; p < r.network.patches.size(); ++p) {
    EXPECT_EQ(doc.network.patches[p].n_u(), r.network.patches[p].n_u());
    EXPECT_EQ(doc.network.patches[p].n_v(), r.network.patches[p].n_v());
    EXPECT_EQ(doc.network.patches[p].control_points(), r.network.patches[p].control_points());
    EXPECT_EQ(doc.network.patches[p].knots_u(), r.network.patches[p].knots_u());
    EXPECT_EQ(doc.network.patches[p].knots_v(), r.network.patches[p].knots_v());
  }
  EXPECT_EQ(network_to_json(doc.network, doc.sides), j);

  // A curve whose count is not its opposite side's is refused, naming the side.
  nlohmann::json bad = j;
  for (auto& c : bad["curves"])
    if (c["id"] == net.input.patch_sides[4][2].curve.value()) c["control_points"] = c["control_points"].get<int>() + 1;
  try {
    network_from_json(bad, "bad.json");
    FAIL() << "a side of another count than its opposite side was read";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: patches["), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the opposite side"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace meshfit
