#include "meshfit/export/network_json.h"

#include <gtest/gtest.h>

#include "export_check.h"
#include "meshfit/core/error.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using json = nlohmann::json;
using test::cube_network;
using test::fit_test_network;

void expect_same(const NetworkDocument& doc, const test::FittedNetwork& f) {
  EXPECT_EQ(doc.sides, f.input.patch_sides);
  ASSERT_EQ(doc.network.patches.size(), f.network.patches.size());
  for (std::size_t p = 0; p < f.network.patches.size(); ++p) {
    EXPECT_EQ(doc.network.patches[p].control_points(), f.network.patches[p].control_points()) << "patch " << p;
    EXPECT_EQ(doc.network.patches[p].knots_u(), f.network.patches[p].knots_u());
    EXPECT_EQ(doc.network.patches[p].degree_v(), f.network.patches[p].degree_v());
  }
  EXPECT_EQ(doc.network.map.patch, f.network.map.patch);
  EXPECT_EQ(doc.network.map.curve, f.network.map.curve);
  EXPECT_EQ(doc.network.map.n_corners, f.network.map.n_corners);
  EXPECT_EQ(doc.network.unknowns, f.network.unknowns);
}

TEST(NetworkJson, round_trip_is_exact) {
  const test::TempDir dir;
  // The file keeps the C0 numbering of the control points (ControlPointMap with one row per side
  // numbered with the boundary); a G1 fit numbers two rows there, which the file does not record.
  const auto f = fit_test_network(test::disjoint_union(cube_network(4, true), test::grid_network(6, 6, 2, 3), Vec3(3, 0, 0)),
                                  {.control_points = 6, .continuity = Continuity::c0});
  write_network_json(dir / "n.json", f.network, f.input.patch_sides);
  const NetworkDocument doc = read_network_json(dir / "n.json");
  expect_same(doc, f);
  const std::string text = test::read_file(dir / "n.json");
  EXPECT_NE(text.find("\"format\":\"meshfit-network/1\""), std::string::npos);
}

// The reader's message for the document made by `edit` from a valid one.
std::string error_of(const std::function<void(json&)>& edit) {
  static const auto f = fit_test_network(cube_network(3, true), {.control_points = 5});
  json j = network_to_json(f.network, f.input.patch_sides);
  edit(j);
  try {
    (void)network_from_json(j, "doc.json");
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(NetworkJson, reader_names_what_is_wrong_and_where) {
  struct Case {
    std::function<void(json&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](json& j) { j["format"] = "meshfit-network/2"; }, "doc.json: format: expected \"meshfit-network/1\""},
      {[](json& j) { j.erase("knots"); }, "missing key \"knots\""},
      {[](json& j) { j["degree"] = 0; }, "degree: 0 is out of range"},
      {[](json& j) { j["knots"][5] = 0.9; }, "doc.json: knots:"},
      {[](json& j) { j["knots"][0] = 0.1; }, "knots"},
      {[](json& j) { j["patches"][2]["control_points"].erase(3); }, "patches[2].control_points: expected 25 control points"},
      {[](json& j) { j["patches"][1]["control_points"][7] = {0, "x", 0}; }, "patches[1].control_points[7][1]: expected a number"},
      {[](json& j) { j["patches"][0]["control_points"][0][0] = 5.0; }, "differs from the same shared control point"},
      {[](json& j) { j["patches"][3]["sides"][1] = {99, true}; }, "patches[3].sides[1]: curve 99 is not in \"curves\""},
      {[](json& j) { j["patches"][3]["sides"][1][1] = !j["patches"][3]["sides"][1][1].get<bool>(); }, "patches[3].sides"},
      {[](json& j) { j["patches"][0]["sides"].erase(3); }, "patches[0].sides: expected 4 sides"},
      {[](json& j) { j["curves"][0]["start"] = 1000; }, "curves[0].start: 1000 is out of range"},
      {[](json& j) { j["curves"][2]["id"] = 0; }, "curve ids must increase"},
      {[](json& j) { j["curves"][0]["id"] = 1e12; }, "curves[0].id: expected an integer"},
      {[](json& j) { j["patches"] = json::array(); }, "patches: no patches"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(c.edit);
    EXPECT_NE(msg.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << msg;
  }
}

TEST(NetworkJson, unreadable_and_malformed_files) {
  const test::TempDir dir;
  EXPECT_THROW(read_network_json(dir / "missing.json"), IoError);
  test::write_file(dir / "bad.json", "{\"format\": ");
  EXPECT_THROW(read_network_json(dir / "bad.json"), InvalidInputError);
}

}  // namespace
}  // namespace meshfit
