// `meshfit segment` with layout outputs on meshes made in code: the layout file, the coloured cut
// mesh, the curves and the report agree with each other; usage and input errors.

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "meshfit/core/error.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/mesh/mesh_hash.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/mesh/write_mesh.h"
#include "segment_layout_check.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

class SegmentLayoutCommand : public testing::TestWithParam<std::string> {};

TEST_P(SegmentLayoutCommand, outputs_agree_with_the_layout) { test::expect_consistent_segment_outputs(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Shapes, SegmentLayoutCommand,
                         testing::Values("shape:icosphere", "shape:plane", "shape:height_field", "shape:torus"),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param.substr(6); });

TEST(SegmentLayoutCommand, cylinder) { test::expect_consistent_segment_outputs("shape:cylinder"); }

TEST(SegmentLayoutCommand, no_smooth_keeps_every_shortest_path) {
  const auto j = test::expect_consistent_segment_outputs("shape:icosphere", {"--no-smooth"});
  ASSERT_FALSE(j.is_null());
  EXPECT_FALSE(j["smooth"].get<bool>());
  EXPECT_EQ(j["smoothed"], 0);
  EXPECT_EQ(j["smoothing_fallbacks"], 0);
}

TEST(SegmentLayoutCommand, quads_makes_every_patch_a_quad) {
  for (const char* shape : {"shape:icosphere", "shape:genus2", "shape:cylinder"}) {
    SCOPED_TRACE(shape);
    const auto j = test::expect_consistent_segment_outputs(shape, {"--quads"});
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["patches"]["triangles"], 0);
    const auto& q = j["quadrangulate"];
    EXPECT_EQ(q["quads_after"], j["patches"]["quads"]);
    EXPECT_EQ(q["quality_after"]["quads"], q["quads_after"]);
    EXPECT_GT(q["triangles_before"].get<int>(), 0);
    EXPECT_EQ(q["triangles_before"].get<int>(), 2 * q["pairs_merged"].get<int>() + q["triangles_split"].get<int>());
    EXPECT_LE(q["quality_after"]["angle_min"].get<double>(), q["quality_after"]["angle_median"].get<double>());
    EXPECT_GT(j["seconds"]["quadrangulate"].get<double>(), 0.0);
  }
}

TEST(SegmentLayoutCommand, layout_alone_is_enough) {
  test::TempDir dir;
  const auto r = test::run_cli({"segment", "shape:icosphere", "-o", (dir / "l.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw("shape:icosphere").build.mesh);
  EXPECT_TRUE(validate_layout(load_layout(dir / "l.json", mesh)).empty());
}

TEST(SegmentLayoutCommand, without_outputs_is_a_usage_error) {
  test::TempDir dir;
  const auto r = test::run_cli({"segment", "shape:icosphere", "--report", (dir / "r.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--layout"), std::string::npos) << r.err;  // the message lists the outputs
  EXPECT_FALSE(std::filesystem::exists(dir / "r.json"));
}

TEST(SegmentLayoutCommand, a_missing_corner_file_is_bad_input_naming_it) {
  test::TempDir dir;
  const std::string missing = (dir / "no_such_corners.txt").string();
  const auto r = test::run_cli({"segment", "shape:icosphere", "--corners", missing, "-o", (dir / "l.json").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such corner file"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "l.json"));
}

TEST(SegmentLayoutCommand, the_tiles_ply_of_a_refined_mesh_is_the_mesh_a_layout_belongs_to) {
  // Given a plate whose handle is one cell thick, so the tiles need a refined mesh,
  test::TempDir dir;
  write_mesh(dir / "plate.off", shapes::holed_plate(1, 1));
  const std::string input = (dir / "plate.off").string();
  // when segmenting it,
  const auto r = test::run_cli({"segment", input, "--tiles", (dir / "t.ply").string(), "--report", (dir / "r.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  ASSERT_GE(j["refinements"].get<int>(), 1);
  // then the tiles PLY read back is the partitioned mesh bit for bit (the hash load_layout checks),
  EXPECT_EQ(mesh_hash(load_mesh_or_throw((dir / "t.ply").string()).build.mesh), j["mesh_hash"].get<std::string>());
  // and the input is not.
  EXPECT_NE(mesh_hash(load_mesh_or_throw(input).build.mesh), j["mesh_hash"].get<std::string>());
}

// build_rough_layout fails on every refined mesh tried (holed_plate(1, 1), (2, 1), (1, 2), torus(40, 3)):
// "cannot route" or "tile N has no vertex of its own". Enable when it lays them out.
TEST(SegmentLayoutCommand, a_layout_of_a_refined_mesh_loads_against_the_tiles_ply) {
  test::TempDir dir;
  write_mesh(dir / "plate.off", shapes::holed_plate(1, 1));
  const std::string input = (dir / "plate.off").string();
  const auto j = test::expect_consistent_segment_outputs(input);  // loads the layout against the tiles PLY
  ASSERT_FALSE(j.is_null());
  EXPECT_TRUE(j["layout_mesh"]["refined"].get<bool>());
  EXPECT_EQ(j["layout_mesh"]["hash"], j["mesh_hash"]);
  // Without --tiles the refined mesh is not written: a warning says so, and the input refuses the layout.
  const auto r = test::run_cli({"segment", input, "-o", (dir / "l.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("add --tiles"), std::string::npos) << r.err;
  const auto original = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(input).build.mesh);
  EXPECT_THROW(load_layout(dir / "l.json", original), InvalidInputError);
}

TEST(SegmentLayoutCommand, tiles_alone_do_not_build_the_layout) {
  test::TempDir dir;
  const auto r = test::run_cli({"segment", "shape:cylinder", "--tiles", (dir / "t.ply").string(), "--report", (dir / "r.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  EXPECT_FALSE(j.contains("patches"));
  EXPECT_FALSE(j["seconds"].contains("layout"));
}

TEST(SegmentLayoutCommand, a_mesh_too_coarse_without_refinement_is_bad_input_and_writes_nothing) {
  // femur.off has two tunnels a few faces wide: without refinement neither tiles nor curves fit.
  test::TempDir dir;
  const auto r = test::run_cli({"segment", test::corpus_mesh("femur.off").string(), "--max-refinements", "0", "-o",
                                (dir / "l.json").string(), "--tiles", (dir / "t.ply").string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("error"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "l.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.ply"));
}

}  // namespace
}  // namespace meshfit
