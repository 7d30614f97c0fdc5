#include "meshfit/layout/layout_json.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "layout/layout_test_util.h"
#include "meshfit/core/error.h"
#include "meshfit/mesh/mesh_hash.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using nlohmann::json;
using test::expect_same_layout;
using test::four_quads;
using test::octahedron;
using test::two_triangles;

// Expects layout_from_json to refuse `j` with a message containing every part.
void expect_refused(const json& j, const std::shared_ptr<const SurfaceMesh>& base, const std::vector<std::string>& parts) {
  try {
    (void)layout_from_json(j, base, "edited.json");
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("edited.json: ", 0), 0u) << m;
    for (const auto& p : parts) EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in: " << m;
  }
}

PatchLayout with_dead_slots() {
  PatchLayout l = two_triangles();
  const CornerId c = l.add_corner(Vertex(20));
  const CurveId k = l.add_curve(c, CornerId(0), {SurfacePoint::at_vertex(Vertex(20)), SurfacePoint::at_vertex(Vertex(0))});
  test::tamper(l, [&](LayoutTables& t) { t.patches.push_back({{{k, true}}, false}); });
  l.remove_curve(k);
  l.remove_corner(c);
  return l;
}

}  // namespace

TEST(LayoutJson, round_trip_is_identical) {
  for (const PatchLayout& l : {four_quads(), two_triangles(), octahedron(3), with_dead_slots(), test::two_quads_at_an_edge_point()}) {
    // Given a valid layout, when it is written as text and read back
    const json j = layout_to_json(l);
    const json back = json::parse(j.dump());
    const PatchLayout loaded = layout_from_json(back, l.base_ptr(), "memory");
    // then the structures and their JSON are the same
    expect_same_layout(l, loaded);
    EXPECT_EQ(layout_to_json(loaded), j);
    EXPECT_EQ(layout_to_json(loaded).dump(), j.dump());
  }
}

TEST(LayoutJson, walked_paths_keep_their_edge_parameters_bitwise) {
  const PatchLayout l = octahedron(3);
  std::size_t edge_points = 0;
  for (const Curve& c : l.curves())
    for (const SurfacePoint& p : c.path) edge_points += !p.is_vertex();
  ASSERT_GT(edge_points, 0u);
  const PatchLayout loaded = layout_from_json(json::parse(layout_to_json(l).dump(2)), l.base_ptr(), "memory");
  expect_same_layout(l, loaded);  // compares t with ==
}

TEST(LayoutJson, doubles_survive_dump_and_parse_exactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> values = {0.1, 1.0 / 3.0, std::nextafter(0.5, 1.0), 5e-324, 1e300, -0.0, 2.0 / 7.0};
  for (int i = 0; i < 1000; ++i) values.push_back(u(rng));
  for (double v : values) {
    const double back = json::parse(json(v).dump()).get<double>();
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(v)) << json(v).dump();
  }
}

TEST(LayoutJson, the_document_names_format_mesh_and_uses_ids_as_positions) {
  const PatchLayout l = with_dead_slots();
  const json j = layout_to_json(l);
  EXPECT_EQ(j.at("format"), "meshfit-layout/1");
  EXPECT_EQ(j.at("mesh").at("hash"), mesh_hash(l.base()));
  EXPECT_EQ(j.at("mesh").at("vertices"), l.base().n_vertices());
  EXPECT_EQ(j.at("mesh").at("faces"), l.base().n_faces());
  for (const char* key : {"corners", "curves", "patches"}) {
    const json& a = j.at(key);
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].at("id"), i) << key;
  }
  EXPECT_EQ(j.at("corners").back().at("alive"), false);
  EXPECT_EQ(j.at("corners").back().size(), 2u);  // a dead slot holds no data
  EXPECT_TRUE(j.at("curves")[1].at("right").is_null());  // the bottom boundary curve
}

TEST(LayoutJson, save_and_load_a_file) {
  test::TempDir dir;
  const PatchLayout l = octahedron(2);
  save_layout(dir / "layout.json", l);
  const PatchLayout loaded = load_layout(dir / "layout.json", l.base_ptr());
  expect_same_layout(l, loaded);
  // The file is the layout's JSON, format first, one line per element.
  const std::string text = test::read_file(dir / "layout.json");
  EXPECT_EQ(json::parse(text), layout_to_json(l));
  EXPECT_EQ(text.rfind("{\n \"format\": \"meshfit-layout/1\",\n", 0), 0u) << text.substr(0, 80);
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')),
            l.corners().size() + l.curves().size() + l.patches().size() + 2 * 3 + 4);
  EXPECT_EQ(layout_to_json(loaded), layout_to_json(l));
  // Saving again over it replaces it whole and leaves no temporary file behind.
  save_layout(dir / "layout.json", loaded);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1u);
}

TEST(LayoutJson, corners_are_written_like_path_points_and_old_vertex_corners_are_read) {
  const PatchLayout l = test::two_quads_at_an_edge_point();
  json j = layout_to_json(l);
  const SurfacePoint p = l.corners()[4].point;
  EXPECT_EQ(j["corners"][4]["point"], json({{"e", {l.base().from_vertex(p.halfedge).value(), l.base().to_vertex(p.halfedge).value()}}, {"t", p.t}}));
  EXPECT_EQ(j["corners"][0]["point"], json({{"v", l.corners()[0].point.vertex.value()}}));
  // A file from before corners could lie inside edges: {"vertex": index}.
  for (std::size_t i = 0; i < 4; ++i) {
    json& c = j["corners"][i];
    c["vertex"] = c["point"]["v"];
    c.erase("point");
  }
  expect_same_layout(l, layout_from_json(j, l.base_ptr(), "old.json"));
  json both = j;
  both["corners"][0]["point"] = {{"v", 0}};
  expect_refused(both, l.base_ptr(), {"corners[0]", "both \"point\" and \"vertex\""});
  json none = j;
  none["corners"][0].erase("vertex");
  expect_refused(none, l.base_ptr(), {"corners[0]", "missing key \"point\""});
}

TEST(LayoutJson, missing_wings_are_derived_from_the_patches) {
  const PatchLayout l = four_quads();
  json j = layout_to_json(l);
  for (json& c : j["curves"])
    for (const char* key : {"left_prev", "left_next", "right_prev", "right_next"}) c.erase(key);
  expect_same_layout(l, layout_from_json(j, l.base_ptr(), "hand-written.json"));
}

TEST(LayoutJson, another_mesh_is_refused) {
  const PatchLayout l = four_quads(8);
  const json j = layout_to_json(l);
  // Another grid: other sizes.
  const auto other = test::make_mesh(shapes::plane_grid(10, 10));
  expect_refused(j, other, {"another mesh", mesh_hash(l.base()), mesh_hash(*other), "81 vertices", "121 vertices"});
  // The same grid with one coordinate moved by one ulp: same sizes, another hash.
  PolygonSoup soup = shapes::plane_grid(8, 8);
  soup.positions[40].z() = std::nextafter(0.0, 1.0);
  const auto moved = test::make_mesh(soup);
  expect_refused(j, moved, {"another mesh", mesh_hash(*moved)});
}

TEST(LayoutJson, broken_text_is_refused_naming_the_file) {
  test::TempDir dir;
  const PatchLayout l = two_triangles();
  const std::string text = layout_to_json(l).dump(1);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {text.substr(0, text.size() / 2), "not valid JSON"},
      {"", "not valid JSON"},
      {"\x89PNG\r\n\x1a\n garbage", "not valid JSON"},
      {"[1, 2, 3]", "expected a JSON object"},
      {"{\"corners\": []}", "no \"format\" key"},
  };
  for (const auto& [content, reason] : cases) {
    test::write_file(dir / "bad.json", content);
    try {
      (void)load_layout(dir / "bad.json", l.base_ptr());
      ADD_FAILURE() << "accepted: " << reason;
    } catch (const InvalidInputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find((dir / "bad.json").string()), std::string::npos) << m;
      EXPECT_NE(m.find(reason), std::string::npos) << m;
    }
  }
  EXPECT_THROW((void)load_layout(dir / "missing.json", l.base_ptr()), IoError);
}

TEST(LayoutJson, malformed_entries_are_refused_naming_the_entry) {
  const PatchLayout l = two_triangles();
  const auto base = l.base_ptr();
  const json good = layout_to_json(l);
  auto edit = [&](const std::function<void(json&)>& fn) {
    json j = good;
    fn(j);
    return j;
  };
  expect_refused(edit([](json& j) { j["format"] = "meshfit-layout/2"; }), base, {"format", "meshfit-layout/2", "meshfit-layout/1"});
  expect_refused(edit([](json& j) { j.erase("curves"); }), base, {"missing key \"curves\""});
  expect_refused(edit([](json& j) { j.erase("mesh"); }), base, {"missing key \"mesh\""});
  expect_refused(edit([](json& j) { j["curves"][2].erase("path"); }), base, {"curves[2]", "missing key \"path\""});
  expect_refused(edit([](json& j) { j["curves"][2]["path"][1] = "x"; }), base, {"curves[2].path[1]", "expected {\"v\""});
  expect_refused(edit([](json& j) { j["curves"][0]["path"][1]["t"] = 1.5; }), base, {"curves[0].path[1].t", "between 0 and 1"});
  expect_refused(edit([](json& j) { j["curves"][0]["path"][1]["e"] = {0, 80}; }), base, {"curves[0].path[1].e", "no edge"});
  expect_refused(edit([](json& j) { j["curves"][1]["path"][0]["v"] = 1000; }), base, {"curves[1].path[0].v", "out of range"});
  expect_refused(edit([](json& j) { j["curves"][0]["start"] = 99; }), base, {"curves[0].start", "corner id 99 is out of range"});
  expect_refused(edit([](json& j) { j["curves"][0]["left"] = -1; }), base, {"curves[0].left", "out of range"});
  expect_refused(edit([](json& j) { j["curves"][0]["left"] = 0.5; }), base, {"curves[0].left", "expected a patch id"});
  expect_refused(edit([](json& j) { j["patches"][1]["sides"][0] = {7, true}; }), base, {"patches[1].sides[0][0]", "out of range"});
  expect_refused(edit([](json& j) { j["patches"][1]["sides"][0] = {1}; }), base, {"patches[1].sides[0]", "[curve, forward]"});
  expect_refused(edit([](json& j) { j["corners"][2]["id"] = 3; }), base, {"corners[2]", "not its position"});
  expect_refused(edit([](json& j) { j["corners"][2]["position"][0] = 0.25; }), base, {"corners[2]", "is not the position"});
  expect_refused(edit([](json& j) { j["patches"][0] = nullptr; }), base, {"patches[0]", "expected an object"});
}

TEST(LayoutJson, an_edited_invalid_layout_is_refused_with_its_violations) {
  const PatchLayout l = four_quads();
  json j = layout_to_json(l);
  // Patch 0's sides reversed: clockwise.
  json& sides = j["patches"][0]["sides"];
  json reversed = json::array();
  for (auto it = sides.rbegin(); it != sides.rend(); ++it) reversed.push_back({(*it)[0], !(*it)[1].get<bool>()});
  sides = reversed;
  expect_refused(j, l.base_ptr(), {"not a valid layout", "patch 0", "clockwise"});
  // A curve moved to another corner.
  json k = layout_to_json(l);
  k["curves"][0]["end"] = 8;
  expect_refused(k, l.base_ptr(), {"not a valid layout", "curve 0"});
}

}  // namespace meshfit
