#include "meshfit/export/export_network.h"

#include <gtest/gtest.h>

#include "export_check.h"
#include "meshfit/core/error.h"
#include "meshfit/export/network_json.h"
#include "meshfit/export/read_cad.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using test::cube_network;
using test::fit_test_network;

std::size_t entries(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(ExportNetwork, writes_every_output_by_extension) {
  const test::TempDir dir;
  const auto f = fit_test_network(cube_network(4, true));
  const std::vector<std::filesystem::path> outputs = {dir / "a.STEP", dir / "a.stp", dir / "a.igs", dir / "a.iges", dir / "a.obj",
                                                      dir / "a.json"};
  const ShapeSummary s = export_network(outputs, f.network, f.input.patch_sides, {.obj_resolution = 3});
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.solids, 1u);
  EXPECT_EQ(entries(dir.path()), outputs.size());
  for (const char* cad : {"a.STEP", "a.stp", "a.igs", "a.iges"}) EXPECT_EQ(summarize_shape(read_cad(dir / cad)).faces, 6u) << cad;
  EXPECT_EQ(read_network_json(dir / "a.json").network.patches.size(), 6u);
  EXPECT_NE(test::read_file(dir / "a.obj").find("g patch_5"), std::string::npos);
}

TEST(ExportNetwork, progress_is_monotone_ends_at_one_and_does_not_change_the_outputs) {
  const test::TempDir dir;
  const auto f = fit_test_network(cube_network(4, true));
  // Given the same export without and with a callback
  export_network({dir / "a.json", dir / "a.obj"}, f.network, f.input.patch_sides, {.obj_resolution = 3});
  std::vector<double> fractions;
  const ExportOptions reporting{.obj_resolution = 3, .progress = [&fractions](double x) { fractions.push_back(x); }};
  const ShapeSummary s = export_network({dir / "b.json", dir / "b.obj", dir / "b.step"}, f.network, f.input.patch_sides, reporting);
  // Then the fractions are a progress and the files are the same
  test::expect_progress(fractions);
  EXPECT_GT(fractions.size(), 3u);  // the faces built, the check, each output
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(test::read_file(dir / "b.json"), test::read_file(dir / "a.json"));
  EXPECT_EQ(test::read_file(dir / "b.obj"), test::read_file(dir / "a.obj"));
}

TEST(ExportNetwork, unknown_extension_or_repeated_path_is_refused_before_anything_is_written) {
  const test::TempDir dir;
  const auto f = fit_test_network(cube_network(3, true));
  for (const auto& outputs : std::vector<std::vector<std::filesystem::path>>{
           {dir / "a.step", dir / "a.stl"}, {dir / "a.step", dir / "noext"}, {dir / "a.step", dir / "." / "a.step"}}) {
    EXPECT_THROW(export_network(outputs, f.network, f.input.patch_sides), InvalidInputError);
    EXPECT_EQ(entries(dir.path()), 0u);
  }
  try {
    (void)export_format(dir / "x.3mf");
    ADD_FAILURE() << "no error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.3mf"), std::string::npos);
  }
}

TEST(ExportNetwork, a_failed_output_removes_the_outputs_already_written) {
  const test::TempDir dir;
  const auto f = fit_test_network(cube_network(3, true));
  const auto bad = dir / "missing" / "b.iges";
  try {
    (void)export_network({dir / "a.step", dir / "a.json", bad}, f.network, f.input.patch_sides);
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(dir.path()), 0u) << "no output and no temporary file left";
}

TEST(ExportNetwork, an_invalid_shape_is_an_error_with_the_reason_and_no_file) {
  const test::TempDir dir;
  const auto f = fit_test_network(test::grid_network(4, 4, 2, 1));
  PatchSides sides = f.input.patch_sides;
  std::swap(sides[1][1], sides[1][3]);
  std::swap(sides[1][0], sides[1][2]);
  try {
    (void)export_network({dir / "a.step"}, f.network, sides);
    ADD_FAILURE() << "no error";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("invalid"), std::string::npos);
  }
  EXPECT_EQ(entries(dir.path()), 0u);
}

}  // namespace
}  // namespace meshfit
