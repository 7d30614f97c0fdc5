// `meshfit segment`: exit codes, the tiles PLY, the report.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "meshfit/mesh/read_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/mesh/write_mesh.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

TEST(SegmentCommand, writes_tiles_and_a_report) {
  test::TempDir dir;
  const auto r = test::run_cli({"segment", "shape:torus", "--tiles", (dir / "t.ply").string(), "--report", (dir / "r.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  for (const char* key : {"tiles", "corners", "corners_by_reason", "valid", "rounds", "seconds"}) EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"read", "tiles"}) EXPECT_TRUE(j["seconds"].contains(key)) << key;
  // Peak memory in bytes (getrusage gives kilobytes): any process that built a mesh holds more than 1 MiB.
  EXPECT_GT(j["peak_rss_bytes"].get<std::size_t>(), std::size_t{1} << 20);
  EXPECT_TRUE(j["valid"].get<bool>());
  std::size_t sum = 0;
  for (const auto& [k, v] : j["corners_by_reason"].items()) sum += v.get<std::size_t>();
  EXPECT_EQ(sum, j["corners"].get<std::size_t>());
  EXPECT_EQ(j["corners_by_reason"]["seed"], 1);
  // The PLY holds every face with its tile id.
  const std::string ply = test::read_file(dir / "t.ply");
  EXPECT_NE(ply.find("property int tile"), std::string::npos);
  EXPECT_NE(ply.find("property uchar red"), std::string::npos);
  EXPECT_EQ(read_mesh(dir / "t.ply").n_faces(), j["faces"].get<std::size_t>());
}

TEST(SegmentCommand, progress_shows_the_segment_stage_in_percent_and_quiet_shows_nothing) {
  test::TempDir dir;
  const std::vector<std::string> args = {"segment", "shape:torus", "-o", (dir / "l.json").string()};
  // Forced (stderr is a file here): every whole percent of the segmentation.
  std::vector<std::string> forced = args;
  forced.push_back("--progress");
  const test::CliResult shown = test::run_cli(forced);
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  const std::vector<int> p = test::stage_percentages(shown.err, "segment");
  ASSERT_FALSE(p.empty()) << shown.err;
  EXPECT_TRUE(std::is_sorted(p.begin(), p.end()));
  EXPECT_TRUE(std::any_of(p.begin(), p.end(), [](int x) { return x > 0 && x < 100; }));
  EXPECT_EQ(p.back(), 100);
  for (const char* stage : {"read", "segment", "validate", "check", "write"})
    EXPECT_NE(shown.err.find(std::string(stage) + " "), std::string::npos) << stage << " in:\n" << shown.err;
  // Tiles only: the stage is the tiles' growth.
  const test::CliResult tiles = test::run_cli({"segment", "shape:torus", "--tiles", (dir / "t.ply").string(), "--progress"});
  ASSERT_EQ(tiles.exit_code, 0) << tiles.err;
  const std::vector<int> tile_percentages = test::stage_percentages(tiles.err, "segment");
  ASSERT_FALSE(tile_percentages.empty()) << tiles.err;
  EXPECT_EQ(tile_percentages.back(), 100);
  EXPECT_NE(test::expect_no_progress_unless_forced(args).out.find("patches: "), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "l.json"));
}

TEST(SegmentCommand, user_corners_from_a_file) {
  test::TempDir dir;
  test::write_file(dir / "c.txt", "# two corners on the unit sphere\n0 0 1\n0 0 -1\n");
  const auto r = test::run_cli({"segment", "shape:icosphere", "--corners", (dir / "c.txt").string(), "--tiles", (dir / "t.ply").string(),
                                "--report", (dir / "r.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  EXPECT_EQ(j["corners_by_reason"]["user"], 2);
  EXPECT_EQ(j["corners_by_reason"]["seed"], 0);
  EXPECT_TRUE(j["valid"].get<bool>());
}

TEST(SegmentCommand, a_corner_off_the_mesh_exits_3_naming_it) {
  test::TempDir dir;
  test::write_file(dir / "c.json", R"({"corners": [[0, 0, 1], [5, 5, 5]]})");
  const auto r = test::run_cli({"segment", "shape:icosphere", "--corners", (dir / "c.json").string(), "--tiles", (dir / "t.ply").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("corner 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(5, 5, 5)"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "t.ply"));
}

//! The report of `meshfit segment shape:NAME --tiles ... --report ...` with the extra options.
nlohmann::json segment_report(const test::TempDir& dir, const std::string& shape, std::vector<std::string> extra) {
  std::vector<std::string> args = {"segment", shape, "--tiles", (dir / "t.ply").string(), "--report", (dir / "r.json").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = test::run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(test::read_file(dir / "r.json")) : nlohmann::json::object();
}

TEST(SegmentCommand, patch_size_adds_size_corners_and_smaller_sizes_add_more) {
  test::TempDir dir;
  // Given the default (a patch size, no user corners), --patch-size 0 and a smaller size
  const auto by_default = segment_report(dir, "shape:torus", {});
  const auto off = segment_report(dir, "shape:torus", {"--patch-size", "0"});
  const auto fine = segment_report(dir, "shape:torus", {"--patch-size", "0.05", "--min-patch-faces", "0"});
  ASSERT_TRUE(by_default.contains("tiles") && off.contains("tiles") && fine.contains("tiles"));
  // Then only the runs with a size have size corners, and the smaller size has more tiles.
  EXPECT_GT(by_default["corners_by_reason"]["size"].get<std::size_t>(), 0u);
  EXPECT_EQ(off["corners_by_reason"]["size"].get<std::size_t>(), 0u);
  EXPECT_LT(off["tiles"].get<std::size_t>(), by_default["tiles"].get<std::size_t>());
  EXPECT_LT(by_default["tiles"].get<std::size_t>(), fine["tiles"].get<std::size_t>());
  for (const auto* j : {&by_default, &off, &fine}) EXPECT_TRUE((*j)["valid"].get<bool>());
  // The same options give the same tiles.
  const auto again = segment_report(dir, "shape:torus", {"--patch-size", "0.05", "--min-patch-faces", "0"});
  EXPECT_EQ(again["tiles"], fine["tiles"]);
  EXPECT_EQ(again["corners_by_reason"], fine["corners_by_reason"]);
}

TEST(SegmentCommand, user_corners_turn_the_automatic_sizes_off_unless_asked_for) {
  test::TempDir dir;
  test::write_file(dir / "c.txt", "0 0 1\n0 0 -1\n");
  const std::string corners = (dir / "c.txt").string();
  const auto theirs = segment_report(dir, "shape:icosphere", {"--corners", corners});
  EXPECT_EQ(theirs["corners_by_reason"]["size"].get<std::size_t>(), 0u);
  const auto asked = segment_report(dir, "shape:icosphere", {"--corners", corners, "--patch-size", "0.1", "--min-patch-faces", "0"});
  EXPECT_GT(asked["corners_by_reason"]["size"].get<std::size_t>(), 0u);
  EXPECT_EQ(asked["corners_by_reason"]["user"].get<std::size_t>(), 2u);
}

TEST(SegmentCommand, bad_sizes_and_angles_exit_3_and_non_numbers_are_usage_errors) {
  test::TempDir dir;
  const std::vector<std::vector<std::string>> bad = {
      {"--patch-size", "-0.1"}, {"--patch-size", "11"}, {"--crease-angle", "180"}, {"--crease-angle", "-5"}, {"--min-patch-faces", "-1"}};
  for (const auto& extra : bad) {
    std::vector<std::string> args = {"segment", "shape:icosphere", "--tiles", (dir / "t.ply").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 3) << extra[0] << " " << extra[1];
    EXPECT_NE(r.err.find(extra[0]), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "t.ply"));
    // fit refuses them the same way, writing nothing.
    std::vector<std::string> fit = {"fit", "shape:icosphere", "-o", (dir / "f.step").string()};
    fit.insert(fit.end(), extra.begin(), extra.end());
    EXPECT_EQ(test::run_cli(fit).exit_code, 3) << extra[0] << " " << extra[1];
    EXPECT_FALSE(std::filesystem::exists(dir / "f.step"));
  }
  EXPECT_EQ(test::run_cli({"segment", "shape:icosphere", "--patch-size", "big"}).exit_code, 2);
}

TEST(SegmentCommand, usage_and_input_errors) {
  test::TempDir dir;
  EXPECT_EQ(test::run_cli({"segment", "shape:torus"}).exit_code, 2);  // --tiles missing
  EXPECT_EQ(test::run_cli({"segment", "shape:torus", "--tiles", (dir / "t.ply").string(), "--disk-test", "fuzzy"}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"segment", (dir / "missing.off").string(), "--tiles", (dir / "t.ply").string()}).exit_code, 3);
  test::write_file(dir / "bad.txt", "1 2\n");
  const auto r = test::run_cli({"segment", "shape:torus", "--corners", (dir / "bad.txt").string(), "--tiles", (dir / "t.ply").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("line 1"), std::string::npos) << r.err;
}

TEST(SegmentCommand, same_seed_same_tiles) {
  test::TempDir dir;
  for (const char* name : {"a.ply", "b.ply"})
    ASSERT_EQ(test::run_cli({"segment", "shape:two_spheres", "--seed", "11", "--tiles", (dir / name).string()}).exit_code, 0);
  EXPECT_EQ(test::read_file(dir / "a.ply"), test::read_file(dir / "b.ply"));
}

TEST(SegmentCommand, paper_disk_test_option) {
  // Given a 5x5 grid, where the paper's literal disk test meets faces filling a notch and still
  // converges (GrowTiles.paper_disk_test_adds_more_corners_than_the_exact_one),
  test::TempDir dir;
  write_mesh(dir / "grid.off", shapes::plane_grid(5, 5));
  auto segment = [&](const std::string& disk_test) {
    const auto r = test::run_cli({"segment", (dir / "grid.off").string(), "--disk-test", disk_test, "--tiles",
                                  (dir / (disk_test + ".ply")).string(), "--report", (dir / (disk_test + ".json")).string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(test::read_file(dir / (disk_test + ".json")));
  };
  // when segmented with each test, the report names the test used, and the paper's adds
  // non-disk corners the exact one does not need;
  const auto exact = segment("exact"), paper = segment("paper");
  EXPECT_EQ(exact["disk_test"], "exact");
  EXPECT_EQ(paper["disk_test"], "paper");
  EXPECT_TRUE(paper["valid"].get<bool>());
  EXPECT_GT(paper["corners_by_reason"]["non_disk"].get<int>(), exact["corners_by_reason"]["non_disk"].get<int>());
  EXPECT_GT(paper["tiles"].get<int>(), exact["tiles"].get<int>());
  // on the dense 32x32 plane, where the exact test converges, the paper's runs out of corners even
  // on the refined mesh: a topology error (exit 3) that says so.
  const auto dense = test::run_cli({"segment", "shape:plane", "--disk-test", "paper", "--tiles", (dir / "t.ply").string()});
  EXPECT_EQ(dense.exit_code, 3);
  EXPECT_NE(dense.err.find("did not converge"), std::string::npos) << dense.err;
  EXPECT_EQ(test::run_cli({"segment", "shape:plane", "--tiles", (dir / "t.ply").string()}).exit_code, 0);
}

TEST(SegmentCommand, a_tiny_handle_is_refined_and_the_refined_mesh_written) {
  // Given a genus-1 plate one cell thick, where tiles run out of faces around the hole,
  test::TempDir dir;
  write_mesh(dir / "plate.off", shapes::holed_plate(1, 1));
  // when segmenting it, the mesh is refined there and the written PLY is the refined mesh;
  const auto r = test::run_cli({"segment", (dir / "plate.off").string(), "--tiles", (dir / "t.ply").string(), "--report",
                                (dir / "r.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_GE(j["refinements"].get<int>(), 1);
  EXPECT_EQ(j["refined_because"].size(), j["refinements"].get<std::size_t>());
  EXPECT_GT(j["faces"].get<std::size_t>(), j["input_faces"].get<std::size_t>());
  EXPECT_EQ(read_mesh(dir / "t.ply").n_faces(), j["faces"].get<std::size_t>());
  // and with refinement switched off it fails, saying which condition and where.
  const auto off = test::run_cli({"segment", (dir / "plate.off").string(), "--max-refinements", "0", "--tiles", (dir / "u.ply").string()});
  EXPECT_EQ(off.exit_code, 3);
  EXPECT_NE(off.err.find("did not converge"), std::string::npos) << off.err;
  EXPECT_NE(off.err.find("more_than_four"), std::string::npos) << off.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "u.ply"));
}

TEST(SegmentCommand, report_counts_no_refinement_when_none_is_needed) {
  test::TempDir dir;
  const auto r = test::run_cli({"segment", "shape:torus", "--tiles", (dir / "t.ply").string(), "--report", (dir / "r.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  EXPECT_EQ(j["refinements"], 0);
  EXPECT_EQ(j["refined_faces"], 0);
  EXPECT_EQ(j["faces"], j["input_faces"]);
}

}  // namespace
}  // namespace meshfit
