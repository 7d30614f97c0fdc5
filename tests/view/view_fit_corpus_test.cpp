// The viewer's fit on a dev-corpus mesh whose layout leaves triangles no pairing can match: the
// "walk" option reaches the quadrangulation.

#include <gtest/gtest.h>

#include "meshfit/mesh/load_mesh.h"
#include "support/fit_check.h"
#include "support/test_support.h"
#include "view_test_util.h"

namespace meshfit {
namespace {

TEST(ViewFitCorpus, walking_left_over_triangles_is_an_option_of_the_fit) {
  // Given elephant segmented with the CLI's default size and crease corners (the pairing leaves
  // triangles over, with quads between them),
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh("elephant.off").string()).build.mesh);
  SegmentLayoutOptions segment;
  segment.tiles.tiles.max_tile_radius = 0.1;
  segment.tiles.tiles.min_tile_faces = 200;
  segment.tiles.tiles.crease_angle = 45;
  view::ViewApi api(view::ViewSession(mesh, {}, segment), test::small_page());
  auto fit = [&](const nlohmann::json& options) {
    const view::ApiResponse r = api.handle({"POST", "/api/fit", options.dump(), "application/json", ""});
    EXPECT_EQ(r.status, 200) << r.body;
    return r.json();
  };
  // when fitted by default they are joined through the quads between them, in pairs,
  const nlohmann::json walked = fit({{"control_points", 4}, {"corrections", 0}});
  EXPECT_TRUE(walked["options"]["walk"].get<bool>());
  const nlohmann::json& wq = walked["quadrangulation"];
  EXPECT_GT(wq["triangles_walked"].get<int>(), 0);
  EXPECT_EQ(wq["triangles_walked"].get<int>() % 2, 0);
  EXPECT_EQ(wq["triangles_split"].get<int>(), 0);
  // and with "walk": false the same pairing leaves the same triangles over, each split into three,
  // with more patches.
  const nlohmann::json split = fit({{"control_points", 4}, {"corrections", 0}, {"walk", false}});
  EXPECT_FALSE(split["options"]["walk"].get<bool>());
  const nlohmann::json& sq = split["quadrangulation"];
  EXPECT_EQ(sq["pairs_merged"], wq["pairs_merged"]);
  EXPECT_EQ(sq["triangles_walked"].get<int>(), 0);
  EXPECT_EQ(sq["triangles_to_boundary"].get<int>(), 0);
  EXPECT_EQ(sq["triangles_split"].get<int>(), wq["triangles_walked"].get<int>() + wq["triangles_to_boundary"].get<int>());
  EXPECT_GT(split["patches"].get<int>(), walked["patches"].get<int>());
  EXPECT_EQ(split["c0_gap"].get<double>(), 0.0);
  EXPECT_EQ(walked["c0_gap"].get<double>(), 0.0);
  // The downloaded STEP file of the last fit, measured by the independent checker.
  const view::ApiResponse step = api.handle({"GET", "/api/fit.step", "", "", ""});
  ASSERT_EQ(step.status, 200);
  test::TempDir dir;
  test::write_file(dir / "fit.step", step.body);
  test::expect_step_matches_fit(dir / "fit.step", test::check_mesh(*mesh), split["patches"].get<std::size_t>(),
                                split["deviation"]["max_relative"].get<double>());
}

}  // namespace
}  // namespace meshfit
