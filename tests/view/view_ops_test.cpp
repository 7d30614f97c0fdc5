// The layout edits of the viewer's API (merge, split, move_corner, reroute_curve), each one
// edit-script operation: applied by the library's own edit, refused with its reason and no change,
// and the session's script replayed by the library (as `meshfit fit --edits` does) gives the same
// layout.

#include <algorithm>
#include <iostream>
#include <limits>
#include <regex>

#include <gtest/gtest.h>

#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/layout/segment_layout.h"
#include "support/test_support.h"
#include "view_test_util.h"

namespace meshfit {
namespace {

using view::ApiResponse;

std::vector<Vec3> curve_points(const nlohmann::json& curve) {
  const std::vector<float> xyz = curve["xyz"].get<std::vector<float>>();
  std::vector<Vec3> points;
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) points.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  return points;
}

Vec3 point(const nlohmann::json& p) { return {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()}; }
nlohmann::json json_point(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

class ViewOpsTest : public ::testing::Test {
 protected:
  ViewOpsTest() : mesh_(test::shape_mesh(shapes::icosphere(3))), api_(view::ViewSession(mesh_, {}), test::small_page()) {}

  ApiResponse get(const std::string& path) { return api_.handle({"GET", path, "", "", ""}); }
  ApiResponse edit(const nlohmann::json& op) { return api_.handle({"POST", "/api/edit", op.dump(), "application/json", ""}); }
  ApiResponse edit_text(const std::string& body) { return api_.handle({"POST", "/api/edit", body, "application/json", ""}); }
  nlohmann::json layout() { return test::layout_document(api_); }
  nlohmann::json session() { return get("/api/session").json(); }

  const nlohmann::json& patch(const nlohmann::json& l, long id) {
    for (const auto& p : l["patches"])
      if (p["id"] == id) return p;
    throw std::runtime_error("no patch " + std::to_string(id));
  }
  const nlohmann::json& curve(const nlohmann::json& l, long id) {
    for (const auto& c : l["curves"])
      if (c["id"] == id) return c;
    throw std::runtime_error("no curve " + std::to_string(id));
  }
  const nlohmann::json& corner(const nlohmann::json& l, long id) {
    for (const auto& c : l["corners"])
      if (c["id"] == id) return c;
    throw std::runtime_error("no corner " + std::to_string(id));
  }
  // Two neighbouring triangle patches.
  std::pair<long, long> triangle_pair(const nlohmann::json& l) {
    for (const auto& p : l["patches"]) {
      if (p["kind"] != "triangle") continue;
      for (const auto& n : p["neighbours"])
        if (!n.is_null() && patch(l, n.get<long>())["kind"] == "triangle") return {p["id"].get<long>(), n.get<long>()};
    }
    return {-1, -1};
  }

  // The error has the status and these words; nothing changed.
  void expect_refused(const nlohmann::json& op, int status, const std::string& words) {
    SCOPED_TRACE(op.dump());
    const nlohmann::json before = session();
    const std::string text = get("/api/layout.json").body;
    const ApiResponse r = edit(op);
    EXPECT_EQ(r.status, status) << r.body;
    EXPECT_NE(r.json()["error"].get<std::string>().find(words), std::string::npos) << r.body;
    EXPECT_EQ(session(), before);
    EXPECT_EQ(get("/api/layout.json").body, text);
  }

  // The session's edit script replayed by the library on a fresh segmentation of the input.
  std::string replayed_layout() {
    PatchLayout replay = segment_layout(mesh_).rough.layout;
    apply_edit_script(replay, parse_edit_script_text(get("/api/edits.json").body, "edits.json"));
    return layout_to_text(replay);
  }

  std::shared_ptr<const SurfaceMesh> mesh_;
  view::ViewApi api_;
};

TEST_F(ViewOpsTest, merge_makes_two_neighbouring_triangles_one_quad) {
  // Given two neighbouring triangle patches,
  const nlohmann::json l = layout();
  const auto [a, b] = triangle_pair(l);
  ASSERT_GE(a, 0) << "the sphere's layout has no two neighbouring triangles";
  const nlohmann::json before = session();
  // when they are merged,
  const ApiResponse r = edit({{"op", "merge"}, {"patches", {a, b}}});
  ASSERT_EQ(r.status, 200) << r.body;
  // then there is one quad more, two triangles fewer, patch a is a quad and b is gone.
  const nlohmann::json s = r.json();
  EXPECT_EQ(s["layout"]["patches"]["triangles"], before["layout"]["patches"]["triangles"].get<int>() - 2);
  EXPECT_EQ(s["layout"]["patches"]["quads"], before["layout"]["patches"]["quads"].get<int>() + 1);
  EXPECT_EQ(get("/api/patches/" + std::to_string(a)).json()["kind"], "quad");
  EXPECT_EQ(get("/api/patches/" + std::to_string(b)).status, 404);
  const nlohmann::json script = get("/api/edits.json").json();
  ASSERT_EQ(script["edits"].size(), 1u);
  EXPECT_EQ(script["edits"][0]["op"], "merge");
  EXPECT_EQ(replayed_layout(), get("/api/layout.json").body);
}

TEST_F(ViewOpsTest, refused_and_malformed_merges_change_nothing) {
  const nlohmann::json l = layout();
  const auto [a, b] = triangle_pair(l);
  ASSERT_GE(a, 0);
  expect_refused({{"op", "merge"}, {"patches", {a, a}}}, 422, "merge");
  expect_refused({{"op", "merge"}, {"patches", {a, 100000}}}, 422, "100000");
  ASSERT_EQ(edit({{"op", "merge"}, {"patches", {a, b}}}).status, 200);
  // a is a quad now: only triangles merge. (The layout is held: patch() returns a reference into it.)
  const nlohmann::json merged = layout();
  for (const auto& n : patch(merged, a)["neighbours"])
    if (!n.is_null()) expect_refused({{"op", "merge"}, {"patches", {a, n}}}, 422, "triangle");
  expect_refused({{"op", "merge"}, {"patches", "1, 2"}}, 400, "patches");
  expect_refused({{"op", "merge"}, {"patches", {1}}}, 400, "patches");
  expect_refused({{"op", "merge"}, {"patches", {a, b}}, {"extra", 1}}, 400, "unknown key \"extra\"");
}

TEST_F(ViewOpsTest, split_cuts_a_patch_between_two_boundary_points) {
  // Given a triangle patch, the middle of its first side and the corner opposite,
  const nlohmann::json l = layout();
  const nlohmann::json* triangle = nullptr;
  for (const auto& p : l["patches"])
    if (p["kind"] == "triangle") triangle = &p;
  ASSERT_NE(triangle, nullptr);
  const long id = (*triangle)["id"].get<long>();
  const std::vector<Vec3> side = curve_points(curve(l, (*triangle)["sides"][0]["curve"].get<long>()));
  const Vec3 from = side[side.size() / 2];
  const Vec3 to = point(corner(l, (*triangle)["corners"][2].get<long>())["position"]);
  const std::size_t patches_before = l["patches"].size();
  // when the patch is split between them,
  const ApiResponse r = edit({{"op", "split"}, {"patch", id}, {"from", json_point(from)}, {"to", json_point(to)}});
  ASSERT_EQ(r.status, 200) << r.body;
  // then there is one patch more, the layout is the library's (replayed), and a split between two
  // points of one side is refused.
  EXPECT_EQ(layout()["patches"].size(), patches_before + 1);
  EXPECT_EQ(replayed_layout(), get("/api/layout.json").body);
  // Its longest side, between two of that side's points.
  const nlohmann::json l1 = layout();
  std::vector<Vec3> side1;
  for (const auto& sd : patch(l1, id)["sides"]) {
    std::vector<Vec3> path = curve_points(curve(l1, sd["curve"].get<long>()));
    if (path.size() > side1.size()) side1 = std::move(path);
  }
  ASSERT_GE(side1.size(), 4u);
  expect_refused({{"op", "split"}, {"patch", id}, {"from", json_point(side1[1])}, {"to", json_point(side1[side1.size() - 2])}}, 422,
                 "split");
  expect_refused({{"op", "split"}, {"patch", 100000}, {"from", json_point(from)}, {"to", json_point(to)}}, 422, "100000");
  expect_refused({{"op", "split"}, {"patch", id}, {"from", json_point(from)}}, 400, "\"to\"");
}

TEST_F(ViewOpsTest, move_corner_puts_the_corner_on_another_vertex) {
  // Given an interior corner and a point a few edges along one of its curves,
  const nlohmann::json l = layout();
  const nlohmann::json& k = l["curves"][0];
  const std::vector<Vec3> path = curve_points(k);
  ASSERT_GE(path.size(), 6u);
  const long c = k["start"].get<long>();
  const long vertex_before = corner(l, c)["vertex"].get<long>();
  const Vec3 to = path[path.size() / 3];
  // when the corner is moved there,
  const ApiResponse r = edit({{"op", "move_corner"}, {"corner", c}, {"to", json_point(to)}});
  ASSERT_EQ(r.status, 200) << r.body;
  // then it sits on the mesh vertex nearest to that point, and replaying the script agrees.
  const nlohmann::json after = layout();
  const nlohmann::json& moved = corner(after, c);
  EXPECT_NE(moved["vertex"].get<long>(), vertex_before);
  EXPECT_LT((point(moved["position"]) - to).norm(), 0.2);
  EXPECT_EQ(replayed_layout(), get("/api/layout.json").body);
  expect_refused({{"op", "move_corner"}, {"corner", 100000}, {"to", json_point(to)}}, 422, "100000");
  expect_refused({{"op", "move_corner"}, {"corner", c}, {"to", {5, 5, 5}}}, 422, "move_corner");
  expect_refused({{"op", "move_corner"}, {"corner", "c"}, {"to", json_point(to)}}, 400, "corner");
}

TEST_F(ViewOpsTest, reroute_curve_passes_the_curve_through_the_point) {
  // Given a curve and a point off it, a little into its left patch,
  const nlohmann::json l = layout();
  const nlohmann::json& k = l["curves"][0];
  const std::vector<Vec3> path = curve_points(k);
  Vec3 centre = Vec3::Zero();
  const nlohmann::json& left = patch(l, k["left"].get<long>());
  for (const auto& c : left["corners"]) centre += point(corner(l, c.get<long>())["position"]);
  centre /= static_cast<double>(left["corners"].size());
  const Vec3 middle = path[path.size() / 2];
  const Vec3 through = (middle + 0.25 * (centre - middle)).normalized();
  double before = 1e300;
  for (const Vec3& p : path) before = std::min(before, (p - through).norm());
  // when the curve is re-routed through it,
  const ApiResponse r = edit({{"op", "reroute_curve"}, {"curve", k["id"]}, {"through", json_point(through)}});
  ASSERT_EQ(r.status, 200) << r.body;
  // then the curve passes (within an edge) through it, and replaying the script agrees.
  double after = 1e300;
  const nlohmann::json rerouted = layout();
  for (const Vec3& p : curve_points(curve(rerouted, k["id"].get<long>()))) after = std::min(after, (p - through).norm());
  EXPECT_LT(after, before);
  EXPECT_LT(after, 0.1);
  EXPECT_EQ(replayed_layout(), get("/api/layout.json").body);
  expect_refused({{"op", "reroute_curve"}, {"curve", 100000}, {"through", json_point(through)}}, 422, "100000");
  expect_refused({{"op", "reroute_curve"}, {"curve", k["id"]}}, 400, "\"through\"");
}

TEST_F(ViewOpsTest, a_drag_onto_a_neighbouring_corner_lands_short_of_it_and_replays) {
  // Given an interior curve's two corners,
  const nlohmann::json l = layout();
  const nlohmann::json& k = l["curves"][0];
  const long c = k["start"].get<long>(), b = k["end"].get<long>();
  const Vec3 from = point(corner(l, c)["position"]), onto = point(corner(l, b)["position"]);
  // when the first is dragged onto the second (where it may not go),
  const ApiResponse r = edit({{"op", "move_corner"}, {"corner", c}, {"to", json_point(onto)}});
  // then the move is applied, not refused: the corner sits between, nearer the second than it was,
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json after = layout();
  const Vec3 landed = point(corner(after, c)["position"]);
  EXPECT_NE(corner(after, c)["vertex"], corner(after, b)["vertex"]);
  EXPECT_LT((landed - onto).norm(), (from - onto).norm());
  // the script records the request, and replaying it lands the same way.
  const nlohmann::json script = get("/api/edits.json").json();
  EXPECT_EQ(point(script["edits"][0]["to"]), onto);
  EXPECT_EQ(replayed_layout(), get("/api/layout.json").body);
}

TEST_F(ViewOpsTest, refusals_of_moves_and_reroutes_are_said_in_the_users_terms) {
  // Every corner dragged half way to each far end of its curves, every curve re-routed through a
  // point 40 % of the way from its middle towards its left patch's centre: refusals (422) name
  // what the edit would do, never the routing's or the cut's own words.
  const nlohmann::json l = layout();
  std::size_t refused = 0, tried = 0;
  for (const auto& k : l["curves"]) {
    const Vec3 a = point(corner(l, k["start"].get<long>())["position"]), b = point(corner(l, k["end"].get<long>())["position"]);
    const nlohmann::json& left = patch(l, k["left"].get<long>());
    Vec3 centre = Vec3::Zero();
    for (const auto& c : left["corners"]) centre += point(corner(l, c.get<long>())["position"]);
    centre /= static_cast<double>(left["corners"].size());
    const std::vector<Vec3> path = curve_points(k);
    const Vec3 middle = path[path.size() / 2];
    for (const nlohmann::json& op : {nlohmann::json{{"op", "move_corner"}, {"corner", k["start"]}, {"to", json_point((a + 0.5 * (b - a)).normalized())}},
                                     nlohmann::json{{"op", "reroute_curve"}, {"curve", k["id"]}, {"through", json_point((middle + 0.4 * (centre - middle)).normalized())}}}) {
      ++tried;
      const ApiResponse r = edit(op);
      if (r.status == 200) {
        ASSERT_EQ(api_.handle({"POST", "/api/undo", "", "application/json", ""}).status, 200);
        continue;
      }
      ++refused;
      EXPECT_EQ(r.status, 422) << r.body;
      const std::string why = r.json()["error"].get<std::string>();
      for (const char* internal : {"no plane reaches", "normal section", "cut:", "inside face"})
        EXPECT_EQ(why.find(internal), std::string::npos) << why;
    }
  }
  EXPECT_LT(4 * refused, tried) << refused << " of " << tried << " refused";
  std::cout << refused << " of " << tried << " refused\n";
}

// The region a corner may be moved to (GET /api/corners/ID/region): ascending vertex ids.
std::vector<std::uint32_t> region_vertices(const ApiResponse& r) {
  const nlohmann::json j = r.json();
  std::vector<std::uint32_t> ids = test::decode<std::uint32_t>(j["vertices"]);
  EXPECT_EQ(ids.size(), j["count"].get<std::size_t>());
  return ids;
}

TEST_F(ViewOpsTest, a_move_into_the_corner_s_region_goes_where_asked_and_one_outside_lands_inside_it) {
  // Given an interior corner and the region it may be moved to,
  const nlohmann::json l = layout();
  const nlohmann::json& c = l["corners"][3];
  const std::string id = std::to_string(c["id"].get<long>());
  const ApiResponse r = get("/api/corners/" + id + "/region");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_FALSE(r.json()["on_boundary"].get<bool>());
  const std::vector<std::uint32_t> region = region_vertices(r);
  ASSERT_FALSE(region.empty());
  EXPECT_TRUE(std::is_sorted(region.begin(), region.end()));
  EXPECT_LT(region.back(), mesh_->n_vertices());
  const auto in_region = [&](std::uint32_t v) { return std::binary_search(region.begin(), region.end(), v); };
  // its own vertex is in it, the other corners' are not;
  for (const auto& other : l["corners"]) EXPECT_EQ(in_region(other["vertex"].get<std::uint32_t>()), other["id"] == c["id"]) << other.dump();
  // when it is moved to vertices of the mesh (every 5th),
  std::size_t inside = 0, outside = 0;
  for (std::uint32_t v = 0; v < mesh_->n_vertices(); v += 5) {
    const Vec3 to = mesh_->position(Vertex(std::size_t{v}));
    const ApiResponse m = edit({{"op", "move_corner"}, {"corner", c["id"]}, {"to", json_point(to)}});
    ASSERT_EQ(m.status, 200) << m.body;
    const nlohmann::json applied = m.json()["applied"];
    SCOPED_TRACE(applied.dump());
    // then it lands at a vertex of its region, where the layout now has it,
    EXPECT_EQ(applied["corner"], c["id"]);
    EXPECT_TRUE(in_region(applied["vertex"].get<std::uint32_t>()));
    const nlohmann::json after = layout();
    const nlohmann::json& now = corner(after, c["id"].get<long>());
    EXPECT_EQ(applied["vertex"], now["vertex"]);
    EXPECT_EQ(applied["position"], now["position"]);
    // exactly there when the vertex is in the region and the curves can be routed to it, never
    // when it is outside; a landing elsewhere says why.
    if (in_region(v)) {
      ++inside;
      EXPECT_EQ(applied["exact"].get<bool>(), applied["vertex"].get<std::uint32_t>() == v);
    } else {
      ++outside;
      EXPECT_FALSE(applied["exact"].get<bool>());
    }
    if (!applied["exact"].get<bool>()) {
      EXPECT_FALSE(applied["why"].get<std::string>().empty());
    }
    ASSERT_EQ(api_.handle({"POST", "/api/undo", "", "application/json", ""}).status, 200);
  }
  EXPECT_GT(inside, 0u);
  EXPECT_GT(outside, 0u);
}

TEST(ViewOps, a_boundary_corner_s_region_is_its_two_boundary_curves) {
  // Given a corner on the boundary of an open cylinder and its two boundary curves,
  const auto mesh = test::shape_mesh(shapes::open_cylinder(24, 8));
  view::ViewApi api(view::ViewSession(mesh, {}), test::small_page());
  const auto get = [&](const std::string& path) { return api.handle({"GET", path, "", "", ""}); };
  const nlohmann::json l = test::layout_document(api);
  nlohmann::json boundary_corner;
  std::vector<nlohmann::json> curves;
  for (const auto& k : l["curves"])
    if (k["boundary"].get<bool>()) {
      if (boundary_corner.is_null()) boundary_corner = k["start"];
      if (k["start"] == boundary_corner || k["end"] == boundary_corner) curves.push_back(k);
    }
  ASSERT_FALSE(boundary_corner.is_null());
  ASSERT_EQ(curves.size(), 2u);
  // when its region is asked for,
  const ApiResponse r = get("/api/corners/" + boundary_corner.dump() + "/region");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_TRUE(r.json()["on_boundary"].get<bool>());
  // then it is the vertices along the two curves, their far ends excluded: boundary vertices on them.
  const std::vector<std::uint32_t> region = region_vertices(r);
  std::size_t on_curves = 0;
  for (const nlohmann::json& k : curves) on_curves += curve_points(k).size() - 1;
  EXPECT_EQ(region.size() + 1, on_curves);  // the corner's own point ends both
  for (const std::uint32_t v : region) {
    EXPECT_TRUE(mesh->is_boundary(Vertex(std::size_t{v}))) << v;
    double nearest = std::numeric_limits<double>::infinity();
    for (const nlohmann::json& k : curves)
      for (const Vec3& p : curve_points(k)) nearest = std::min(nearest, (p - mesh->position(Vertex(std::size_t{v}))).norm());
    EXPECT_LT(nearest, 1e-6) << v;
  }
}

TEST_F(ViewOpsTest, the_region_route_answers_bad_ids_with_404_and_other_methods_with_405) {
  EXPECT_EQ(get("/api/corners/9999/region").status, 404);
  EXPECT_EQ(get("/api/corners/x/region").status, 404);
  EXPECT_EQ(get("/api/corners/-1/region").status, 404);
  EXPECT_EQ(get("/api/corners//region").status, 404);
  EXPECT_EQ(api_.handle({"POST", "/api/corners/0/region", "{}", "application/json", ""}).status, 405);
}

TEST_F(ViewOpsTest, a_reroute_says_where_the_curve_passes) {
  // Given an interior curve and a vertex in the middle of its left patch,
  const nlohmann::json l = layout();
  const nlohmann::json& k = l["curves"][0];
  const std::vector<Vec3> path = curve_points(k);
  const Vec3 middle = path[path.size() / 2];
  const nlohmann::json& left = patch(l, k["left"].get<long>());
  Vec3 centre = Vec3::Zero();
  for (const auto& c : left["corners"]) centre += point(corner(l, c.get<long>())["position"]);
  centre = (centre / static_cast<double>(left["corners"].size())).normalized();
  const Vec3 through = (middle + 0.3 * (centre - middle)).normalized();
  // when the curve is re-routed through it,
  const ApiResponse r = edit({{"op", "reroute_curve"}, {"curve", k["id"]}, {"through", json_point(through)}});
  ASSERT_EQ(r.status, 200) << r.body;
  // then the answer says which vertex it passes through, a point of its new path.
  const nlohmann::json applied = r.json()["applied"];
  EXPECT_EQ(applied["curve"], k["id"]);
  const Vec3 at = point(applied["position"]);
  EXPECT_EQ(at, mesh_->position(Vertex(applied["vertex"].get<std::size_t>())));
  double nearest = std::numeric_limits<double>::infinity();
  const nlohmann::json after = layout();
  for (const Vec3& p : curve_points(curve(after, k["id"].get<long>()))) nearest = std::min(nearest, (p - at).norm());
  EXPECT_LT(nearest, 1e-6);
  if (!applied["exact"].get<bool>()) {
    EXPECT_FALSE(applied["why"].get<std::string>().empty());
  }
  // Edits that land nowhere in particular report nothing.
  const auto [a, b] = triangle_pair(layout());
  ASSERT_GE(a, 0);
  EXPECT_TRUE(edit({{"op", "merge"}, {"patches", {a, b}}}).json()["applied"].is_null());
}

TEST_F(ViewOpsTest, a_refusal_that_names_a_place_gives_it_as_at) {
  // Every corner dragged beyond each far end of its curves, every curve re-routed through points
  // of its patches: a 422 whose reason names a place ("... at (x, y, z)") has it as "at", the same
  // point; one that names none has no "at".
  const nlohmann::json l = layout();
  std::size_t with_place = 0, refused = 0;
  const std::regex place_re("\\(([-+0-9.eE]+), ([-+0-9.eE]+), ([-+0-9.eE]+)\\)");
  // Requests at mesh vertices, so that none is refused for being off the mesh.
  const auto on_mesh = [&](const Vec3& p) {
    Vertex best;
    for (std::size_t v = 0; v < mesh_->n_vertices(); ++v)
      if (!best.valid() || (mesh_->position(Vertex(v)) - p).norm() < (mesh_->position(best) - p).norm()) best = Vertex(v);
    return json_point(mesh_->position(best));
  };
  const auto check = [&](const nlohmann::json& op) {
    const ApiResponse r = edit(op);
    if (r.status == 200) {
      ASSERT_EQ(api_.handle({"POST", "/api/undo", "", "application/json", ""}).status, 200);
      return;
    }
    ASSERT_EQ(r.status, 422) << r.body;
    ++refused;
    const nlohmann::json j = r.json();
    const std::string why = j["error"].get<std::string>();
    // The request's own point is quoted first ("cannot move to (...)"): the place is after it.
    const std::size_t reason = why.find("): ");
    std::smatch m;
    const std::string rest = reason == std::string::npos ? why : why.substr(reason + 3);
    if (std::regex_search(rest, m, place_re)) {
      ++with_place;
      ASSERT_TRUE(j.contains("at")) << why;
      const Vec3 at = point(j["at"]);
      EXPECT_LT((at - Vec3(std::stod(m[1].str()), std::stod(m[2].str()), std::stod(m[3].str()))).norm(), 1e-4) << why;
    } else {
      EXPECT_FALSE(j.contains("at")) << why;
    }
  };
  for (const auto& k : l["curves"]) {
    const Vec3 a = point(corner(l, k["start"].get<long>())["position"]), b = point(corner(l, k["end"].get<long>())["position"]);
    for (const double t : {0.5, 1.0, 1.5}) check({{"op", "move_corner"}, {"corner", k["start"]}, {"to", on_mesh((a + t * (b - a)).normalized())}});
    const std::vector<Vec3> path = curve_points(k);
    for (const char* side : {"left", "right"}) {
      const nlohmann::json& p = patch(l, k[side].get<long>());
      for (const auto& c : p["corners"]) {
        const Vec3 q = point(corner(l, c.get<long>())["position"]);
        check({{"op", "reroute_curve"}, {"curve", k["id"]}, {"through", on_mesh((path[path.size() / 2] + 0.8 * (q - path[path.size() / 2])).normalized())}});
      }
    }
  }
  std::cout << refused << " refused, " << with_place << " naming a place\n";
  EXPECT_GT(with_place, 0u) << refused << " refused";
}

TEST_F(ViewOpsTest, a_session_of_every_kind_of_edit_replays_to_the_same_layout) {
  // add a corner, merge, move a corner, undo one, quadrangulate: the script holds what is current.
  const Vec3 at = 1.0005 * mesh_->position(Vertex(17));
  ASSERT_EQ(edit(test::point_op("add_corner", at)).status, 200);
  const auto [a, b] = triangle_pair(layout());
  ASSERT_GE(a, 0);
  ASSERT_EQ(edit({{"op", "merge"}, {"patches", {a, b}}}).status, 200);
  const nlohmann::json merged = layout();
  const nlohmann::json& k = merged["curves"][1];
  const std::vector<Vec3> path = curve_points(k);
  ApiResponse moved = edit({{"op", "move_corner"}, {"corner", k["end"]}, {"to", json_point(path[2 * path.size() / 3])}});
  ASSERT_EQ(moved.status, 200) << moved.body;
  ASSERT_EQ(api_.handle({"POST", "/api/undo", "", "application/json", ""}).status, 200);
  ASSERT_EQ(edit({{"op", "quadrangulate"}}).status, 200);
  EXPECT_EQ(session()["layout"]["patches"]["triangles"], 0);
  const nlohmann::json script = get("/api/edits.json").json();
  ASSERT_EQ(script["edits"].size(), 3u);
  EXPECT_EQ(script["edits"][2]["op"], "quadrangulate");
  EXPECT_EQ(replayed_layout(), get("/api/layout.json").body);
}

// The command line replays a session's download too: `meshfit segment INPUT --edits edits.json
// -o layout.json` writes the session's layout (meshfit fit --edits applies the same script).
TEST(ViewOps, the_downloaded_script_replayed_by_the_command_gives_the_session_s_layout) {
  const auto mesh = test::shape_mesh(shapes::by_name("icosphere"));  // what `shape:icosphere` loads
  view::ViewApi api(view::ViewSession(mesh, {}), test::small_page());
  const auto post = [&](const nlohmann::json& op) { return api.handle({"POST", "/api/edit", op.dump(), "application/json", ""}); };
  const nlohmann::json l = test::layout_document(api);
  long a = -1, b = -1;
  for (const auto& p : l["patches"])
    for (const auto& n : p["neighbours"])
      if (a < 0 && p["kind"] == "triangle" && !n.is_null())
        for (const auto& q : l["patches"])
          if (q["id"] == n && q["kind"] == "triangle") a = p["id"].get<long>(), b = n.get<long>();
  ASSERT_GE(a, 0);
  ASSERT_EQ(post({{"op", "merge"}, {"patches", {a, b}}}).status, 200);
  const Vec3 at = 1.0005 * mesh->position(Vertex(5));
  ASSERT_EQ(post(test::point_op("add_corner", at)).status, 200);
  // A drag onto a neighbouring corner, which lands short of it.
  const nlohmann::json moved = test::layout_document(api);
  const nlohmann::json& k = moved["curves"][0];
  nlohmann::json onto;
  for (const auto& c : moved["corners"])
    if (c["id"] == k["end"]) onto = c["position"];
  ASSERT_EQ(post({{"op", "move_corner"}, {"corner", k["start"]}, {"to", onto}}).status, 200);

  test::TempDir dir;
  test::write_file(dir / "edits.json", api.handle({"GET", "/api/edits.json", "", "", ""}).body);
  const test::CliResult r =
      test::run_cli({"segment", "shape:icosphere", "--edits", (dir / "edits.json").string(), "-o", (dir / "layout.json").string(),
                     "--patch-size", "0", "--crease-angle", "0"});  // the session's options: the library's defaults
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::read_file(dir / "layout.json"), api.handle({"GET", "/api/layout.json", "", "", ""}).body);
}

}  // namespace
}  // namespace meshfit
