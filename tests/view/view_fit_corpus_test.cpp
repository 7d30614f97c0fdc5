// The viewer's fit on corpus meshes: on one whose layout leaves triangles no pairing can match, the
// "walk" option reaches the quadrangulation; on closed ones, the IGES download is a solid without
// free edges.

#include <gtest/gtest.h>

#include <iostream>

#include "meshfit/export/brep_shape.h"
#include "meshfit/export/read_cad.h"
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
    const view::ApiResponse r = test::fit_and_wait(api, options.dump());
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

namespace meshfit {
namespace {

// The IGES download of a closed corpus mesh's fit is one solid as read: its faces share their
// edges (IGES B-rep entities), so no edge is free before any sewing, as in the STEP download; and
// the independent checker reads it valid, one face per patch, within the fit's deviation.
class ViewIgesCorpusTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ViewIgesCorpusTest, the_iges_download_of_a_closed_mesh_reads_back_without_free_edges) {
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(GetParam()).string()).build.mesh);
  SegmentLayoutOptions segment;
  segment.tiles.tiles.max_tile_radius = 0.1;
  segment.tiles.tiles.min_tile_faces = 200;
  segment.tiles.tiles.crease_angle = 45;
  view::ViewApi api(view::ViewSession(mesh, {}, segment), test::small_page());
  const view::ApiResponse r = test::fit_and_wait(api, R"({"control_points": 8, "corrections": 2})");
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json fit = r.json();
  test::TempDir dir;
  for (const char* ext : {"iges", "step"}) {
    SCOPED_TRACE(ext);
    const view::ApiResponse file = api.handle({"GET", std::string("/api/fit.") + ext, "", "", ""});
    ASSERT_EQ(file.status, 200);
    const std::filesystem::path path = dir / (std::string("fit.") + ext);
    test::write_file(path, file.body);
    const ShapeSummary s = summarize_shape(read_cad(path));
    EXPECT_TRUE(s.valid) << s.check_message;
    EXPECT_EQ(s.faces, fit["patches"].get<std::size_t>());
    EXPECT_EQ(s.solids, 1u);
    EXPECT_EQ(s.closed_shells, 1u);
    EXPECT_EQ(s.free_edges, 0u);
    std::cout << GetParam() << " " << ext << ": " << s.faces << " faces, " << s.solids << " solids, " << s.free_edges << " free edges as read\n";
    test::expect_step_matches_fit(path, test::check_mesh(*mesh), fit["patches"].get<std::size_t>(), fit["deviation"]["max_relative"].get<double>());
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, ViewIgesCorpusTest, ::testing::Values("cow.off", "fandisk.off"), test::CorpusTestName{});

}  // namespace
}  // namespace meshfit
