// `meshfit info`: text and JSON output, exit codes.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace meshfit {

TEST(InfoCommand, prints_topology_of_a_built_in_shape) {
  const auto r = test::run_cli({"info", "shape:torus"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("genus 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("problems:        none"), std::string::npos) << r.out;
}

TEST(InfoCommand, json_has_every_field) {
  const auto r = test::run_cli({"info", "--json", "shape:cylinder"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"vertices", "faces", "edges", "boundary_loops", "components", "bounding_box", "mean_edge_length", "problems"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["boundary_loops"], 2);
  EXPECT_GT(j["peak_rss_bytes"].get<std::size_t>(), std::size_t{1} << 20);  // bytes, not getrusage's kilobytes
  EXPECT_EQ(j["components"][0]["genus"], 0);
  EXPECT_EQ(j["components"][0]["euler_characteristic"], 0);
  const auto& bb = j["bounding_box"];
  EXPECT_NEAR(bb["diagonal"].get<double>(), std::sqrt(2.0 * 2.0 + 2.0 * 2.0 + 2.0 * 2.0), 1e-9);
}

TEST(InfoCommand, several_components_are_listed) {
  const auto r = test::run_cli({"info", "--json", "shape:two_spheres"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["components"].size(), 2u);
  ASSERT_EQ(j["problems"].size(), 1u);
  EXPECT_EQ(j["problems"][0]["kind"], "several_components");
}

TEST(InfoCommand, non_manifold_mesh_exits_3_naming_the_file_and_problem) {
  test::TempDir dir;
  const auto path = dir / "fin.off";
  test::write_file(path, "OFF\n5 3 0\n0 0 0\n1 0 0\n0.5 1 0\n0.5 -1 0\n0.5 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  const auto r = test::run_cli({"info", path.string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find(path.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("non-manifold edge"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 8"), std::string::npos) << r.err;
}

TEST(InfoCommand, repair_splits_a_pinched_vertex) {
  test::TempDir dir;
  const auto path = dir / "bowtie.obj";
  test::write_file(path, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n");
  EXPECT_EQ(test::run_cli({"info", path.string()}).exit_code, 3);
  const auto r = test::run_cli({"info", "--json", "--repair", path.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], 6);
  bool reported = false;
  for (const auto& p : j["problems"]) reported |= p["kind"] == "non_manifold_vertex" && p["action"] == "repaired";
  EXPECT_TRUE(reported);
}

TEST(InfoCommand, bad_inputs_exit_3) {
  test::TempDir dir;
  test::write_file(dir / "empty.off", "");
  for (const std::string& input : {(dir / "missing.obj").string(), (dir / "empty.off").string(), dir.path().string(),
                                   std::string("shape:nonsense")}) {
    SCOPED_TRACE(input);
    const auto r = test::run_cli({"info", input});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos);
  }
}

TEST(InfoCommand, usage_errors_exit_2) {
  EXPECT_EQ(test::run_cli({}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"info"}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"info", "--no-such-flag", "shape:torus"}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"--help"}).exit_code, 0);
}

}  // namespace meshfit
