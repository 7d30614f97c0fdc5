// The viewer's JSON API without sockets: every route, malformed requests, unknown ids, oversized
// bodies, refusals that change nothing.

#include "viewer/view_api.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/mesh_hash.h"
#include "support/test_support.h"
#include "view_test_util.h"
#include "viewer/base64.h"
#include "viewer/view_json.h"

namespace meshfit {
namespace {

using view::ApiRequest;
using view::ApiResponse;

using test::decode;

//! A triangle patch of the view's layout document and a neighbour of it; (-1, -1) when there is none.
std::pair<std::int32_t, std::int32_t> triangle_and_neighbour(const nlohmann::json& layout) {
  for (const auto& p : layout["patches"])
    for (const auto& q : p["neighbours"])
      if (!q.is_null() && p["kind"] == "triangle") return {p["id"].get<std::int32_t>(), q.get<std::int32_t>()};
  return {-1, -1};
}

class ViewApiTest : public ::testing::Test {
 protected:
  explicit ViewApiTest(view::ApiOptions options = {})
      : mesh_(test::shape_mesh(shapes::icosphere(3))), api_(view::ViewSession(mesh_, {}), test::small_page(), options) {}

  ApiResponse get(const std::string& path) { return api_.handle({"GET", path, "", "", ""}); }
  ApiResponse post(const std::string& path, const std::string& body, const std::string& type = "application/json") {
    return api_.handle({"POST", path, body, type, ""});
  }
  ApiResponse edit(const nlohmann::json& op) { return post("/api/edit", op.dump()); }
  nlohmann::json session() { return get("/api/session").json(); }
  // A point just off the sphere above a vertex.
  Vec3 above(std::size_t v) const { return 1.0005 * mesh_->position(Vertex(v)); }

  // The error response has the status and a message with these words.
  static void expect_error(const ApiResponse& r, int status, const std::string& words) {
    EXPECT_EQ(r.status, status) << r.body;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["status"], status);
    EXPECT_NE(j["error"].get<std::string>().find(words), std::string::npos) << j["error"];
  }

  std::shared_ptr<const SurfaceMesh> mesh_;
  view::ViewApi api_;
};

TEST_F(ViewApiTest, session_summarizes_the_state) {
  const ApiResponse r = get("/api/session");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.content_type, "application/json; charset=utf-8");
  const nlohmann::json s = r.json();
  EXPECT_EQ(s["mesh"]["hash"], mesh_hash(*mesh_));
  EXPECT_EQ(s["mesh"]["faces"], mesh_->n_faces());
  EXPECT_EQ(s["mesh"]["refined"], false);
  EXPECT_EQ(s["history"]["can_undo"], false);
  EXPECT_EQ(s["edits"], 0);
  EXPECT_EQ(s["operations"], nlohmann::json({"add_corner", "merge", "move_corner", "quadrangulate", "remove_corner", "replace_segment", "reroute_curve", "split"}));
  EXPECT_GT(s["layout"]["patches"]["triangles"].get<int>() + s["layout"]["patches"]["quads"].get<int>(), 0);
}

TEST_F(ViewApiTest, mesh_is_the_positions_and_triangles_as_typed_arrays) {
  const nlohmann::json m = get("/api/mesh").json();
  EXPECT_EQ(m["hash"], mesh_hash(*mesh_));
  const std::vector<float> positions = decode<float>(m["positions"]);
  const std::vector<std::uint32_t> triangles = decode<std::uint32_t>(m["triangles"]);
  ASSERT_EQ(positions.size(), 3 * mesh_->n_vertices());
  ASSERT_EQ(triangles.size(), 3 * mesh_->n_faces());
  for (std::size_t v = 0; v < mesh_->n_vertices(); ++v)
    for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(positions[3 * v + static_cast<std::size_t>(i)], static_cast<float>(mesh_->position(Vertex(v))[i]));
  for (std::size_t f = 0; f < mesh_->n_faces(); ++f)
    for (int i = 0; i < 3; ++i) EXPECT_EQ(triangles[3 * f + static_cast<std::size_t>(i)], static_cast<std::uint32_t>(mesh_->triangles()[f][static_cast<std::size_t>(i)]));
  EXPECT_NEAR(m["bbox"]["diagonal"].get<double>(), 2 * std::sqrt(3.0), 0.2);
}

TEST(ViewMeshFacing, a_closed_mesh_is_seen_from_outside_on_one_side_of_its_faces_an_open_one_on_both) {
  // Given a sphere as made (faces outward), the same sphere with every face turned, two spheres
  // one of them turned, and an open cylinder
  PolygonSoup out = shapes::icosphere(2), in = out;
  for (std::size_t f = 0; f + 1 < in.face_offsets.size(); ++f)
    std::reverse(in.face_indices.begin() + static_cast<std::ptrdiff_t>(in.face_offsets[f]), in.face_indices.begin() + static_cast<std::ptrdiff_t>(in.face_offsets[f + 1]));
  PolygonSoup both = out;
  const auto n = static_cast<std::int64_t>(both.positions.size());
  for (const Vec3& p : in.positions) both.positions.push_back(p + Vec3(5, 0, 0));
  for (std::size_t f = 0; f + 1 < in.face_offsets.size(); ++f) {
    for (std::uint64_t i = in.face_offsets[f]; i < in.face_offsets[f + 1]; ++i) both.face_indices.push_back(in.face_indices[i] + n);
    both.face_offsets.push_back(both.face_indices.size());
  }
  // (built as they are: reading a file turns closed components outward unless told not to)
  BuildOptions as_given;
  as_given.orient_closed_outward = false;
  const auto built = [&](const PolygonSoup& soup) { return build_mesh_or_throw(soup, as_given).mesh; };
  // then the page draws the outer side of closed ones, both sides of the others.
  EXPECT_EQ(view::mesh_facing(built(out)), "outward");
  EXPECT_EQ(view::mesh_facing(built(in)), "inward");
  EXPECT_EQ(view::mesh_facing(built(both)), "both");
  EXPECT_EQ(view::mesh_facing(*test::shape_mesh(both)), "outward");
  EXPECT_EQ(view::mesh_facing(*test::shape_mesh(shapes::open_cylinder(24, 8))), "both");
}

TEST_F(ViewApiTest, tiles_give_every_face_a_tile) {
  const nlohmann::json t = get("/api/tiles").json();
  const std::vector<std::int32_t> face_tile = decode<std::int32_t>(t["face_tile"]);
  ASSERT_EQ(face_tile.size(), mesh_->n_faces());
  const auto n_tiles = t["tiles"].get<std::int32_t>();
  EXPECT_EQ(t["colors"].size(), static_cast<std::size_t>(n_tiles));
  std::set<std::int32_t> used(face_tile.begin(), face_tile.end());
  EXPECT_EQ(used.size(), static_cast<std::size_t>(n_tiles));
  EXPECT_GE(*used.begin(), 0);
  EXPECT_LT(*used.rbegin(), n_tiles);
}

TEST_F(ViewApiTest, layout_lists_patches_covering_the_surface_and_curves_between_their_corners) {
  const nlohmann::json l = test::layout_document(api_);
  double mesh_area = 0, patch_area = 0;
  for (std::size_t f = 0; f < mesh_->n_faces(); ++f) mesh_area += mesh_->face_area(Face(f));
  std::set<std::int32_t> ids;
  for (const auto& p : l["patches"]) {
    ids.insert(p["id"].get<std::int32_t>());
    patch_area += p["area"].get<double>();
    EXPECT_EQ(p["kind"], p["sides"].size() == 3 ? "triangle" : "quad");
    EXPECT_EQ(p["corners"].size(), p["sides"].size());
  }
  EXPECT_NEAR(patch_area, mesh_area, 1e-9 * mesh_area);
  // Every cut face belongs to a listed patch.
  const std::vector<std::int32_t> face_patch = l["cut"]["face_patch"].get<std::vector<std::int32_t>>();
  ASSERT_EQ(face_patch.size(), l["cut"]["faces"].get<std::size_t>());
  for (const std::int32_t p : face_patch) ASSERT_TRUE(ids.count(p)) << p;
  EXPECT_EQ(l["cut"]["triangles"].get<std::vector<std::uint32_t>>().size(), 3 * face_patch.size());
  // A curve's polyline runs from its start corner to its end corner.
  std::map<std::int32_t, Vec3> corner_at;
  for (const auto& c : l["corners"]) corner_at[c["id"].get<std::int32_t>()] = Vec3(c["position"][0], c["position"][1], c["position"][2]);
  for (const auto& k : l["curves"]) {
    const std::vector<float> pts = k["xyz"].get<std::vector<float>>();
    ASSERT_GE(pts.size(), 6u);
    const Vec3 first(pts[0], pts[1], pts[2]), last(pts[pts.size() - 3], pts[pts.size() - 2], pts[pts.size() - 1]);
    EXPECT_LT((first - corner_at.at(k["start"].get<std::int32_t>())).norm(), 1e-6);
    EXPECT_LT((last - corner_at.at(k["end"].get<std::int32_t>())).norm(), 1e-6);
    EXPECT_GT(k["length"].get<double>(), 0);
  }
  EXPECT_TRUE(l["user_corners"].empty());
}

TEST_F(ViewApiTest, the_layout_is_a_bundle_that_sends_of_the_cut_only_what_it_adds_to_the_mesh) {
  const ApiResponse r = get("/api/layout");
  const nlohmann::json l = test::layout_document(api_);
  const view::ViewSession same(mesh_, {});  // the session's state, made again (segmentation is deterministic)
  const CutLayout& cut = same.current().cut;
  // The vertices: the mesh's with their indices, then the ones the cut adds.
  const std::size_t base = l["cut"]["base_vertices"], n = l["cut"]["vertices"];
  EXPECT_EQ(base, mesh_->n_vertices());
  EXPECT_EQ(n, cut.mesh.n_vertices());
  ASSERT_EQ(l["cut"]["added_positions"].size(), 3 * (n - base));
  EXPECT_GT(n, base);
  for (std::size_t v = base; v < n; ++v)
    for (int i = 0; i < 3; ++i)
      EXPECT_FLOAT_EQ(l["cut"]["added_positions"][3 * (v - base) + static_cast<std::size_t>(i)].get<float>(),
                      static_cast<float>(cut.mesh.position(Vertex(v))[i]));
  // The faces: the mesh's, those a curve splits replaced by their pieces, are the cut's faces.
  const std::vector<std::uint32_t> triangles = l["cut"]["triangles"];
  ASSERT_EQ(triangles.size(), 3 * cut.mesh.n_faces());
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f)
    for (std::size_t i = 0; i < 3; ++i) ASSERT_EQ(triangles[3 * f + i], static_cast<std::uint32_t>(cut.mesh.triangles()[f][i])) << f;
  const view::ReadBundle b = view::read_array_bundle(r.body);
  const std::size_t split = b.arrays.at("cut_split_faces").count;
  EXPECT_GT(split, 0u);
  EXPECT_LT(split, mesh_->n_faces() / 2);
  // Compact: the cut's geometry (the vertices it adds, the split faces and their pieces) takes less
  // than its triangles alone would (on a mesh this coarse the curves cross many of its faces).
  std::size_t geometry = 0;
  for (const char* name : {"cut_added_positions", "cut_split_faces", "cut_split_ends", "cut_split_triangles"}) geometry += 4 * b.arrays.at(name).count;
  EXPECT_LT(geometry, 12 * cut.mesh.n_faces());
  // Curves' point ranges tile the one array of points.
  std::size_t next = 0;
  for (const auto& c : l["curves"]) {
    EXPECT_EQ(c["points"][0].get<std::size_t>(), next);
    next += c["points"][1].get<std::size_t>();
  }
  EXPECT_EQ(3 * next, b.arrays.at("curve_points").count);
}

TEST_F(ViewApiTest, an_edit_s_answer_leaves_the_fit_limits_to_their_own_route) {
  const nlohmann::json limits = get("/api/fit/limits").json();
  EXPECT_EQ(session()["fit_limits"], limits);
  EXPECT_GT(limits["quads"].get<int>(), 0);
  const ApiResponse added = edit(test::point_op("add_corner", above(0)));
  ASSERT_EQ(added.status, 200) << added.body;
  EXPECT_TRUE(added.json()["fit_limits"].is_null());
  const nlohmann::json after = get("/api/fit/limits").json();
  EXPECT_EQ(session()["fit_limits"], after);
  const ApiResponse undone = post("/api/undo", "{}");
  ASSERT_EQ(undone.status, 200) << undone.body;
  EXPECT_TRUE(undone.json()["fit_limits"].is_null());
  EXPECT_EQ(get("/api/fit/limits").json(), limits);
}

TEST_F(ViewApiTest, the_tiles_hash_names_the_segmentation_and_changes_only_when_it_does) {
  const std::string tiles = get("/api/session").json()["tiles_hash"];
  EXPECT_EQ(tiles.size(), 16u);
  EXPECT_EQ(get("/api/tiles").json()["tiles_hash"], tiles);
  EXPECT_EQ(test::layout_document(api_)["tiles_hash"], tiles);
  // A merge keeps the tiles; so does adding a corner, a local edit (segmenting the whole mesh
  // again is ViewSession's test).
  const auto [a, b] = triangle_and_neighbour(test::layout_document(api_));
  ASSERT_GE(a, 0);
  const ApiResponse merged = edit({{"op", "merge"}, {"patches", {a, b}}});
  ASSERT_EQ(merged.status, 200) << merged.body;
  EXPECT_EQ(merged.json()["tiles_hash"], tiles);
  const ApiResponse added = edit(test::point_op("add_corner", above(0)));
  ASSERT_EQ(added.status, 200) << added.body;
  EXPECT_EQ(added.json()["tiles_hash"], tiles);
  EXPECT_EQ(get("/api/tiles").json()["tiles_hash"], tiles);
}

TEST_F(ViewApiTest, one_patch_by_id_and_unknown_ids_are_404) {
  const nlohmann::json layout = test::layout_document(api_);
  const nlohmann::json first = layout["patches"][0];
  const ApiResponse r = get("/api/patches/" + std::to_string(first["id"].get<int>()));
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json(), first);
  expect_error(get("/api/patches/999"), 404, "no patch 999 in the layout");
  expect_error(get("/api/patches/-1"), 404, "ids are numbers");
  expect_error(get("/api/patches/abc"), 404, "ids are numbers");
  expect_error(get("/api/patches/"), 404, "ids are numbers");
  expect_error(post("/api/patches/0", "{}"), 405, "only GET");
}

TEST_F(ViewApiTest, an_edit_changes_the_layout_and_returns_the_summary) {
  const std::string before = get("/api/layout.json").body;
  const Vec3 at = above(0);
  const ApiResponse r = edit(test::point_op("add_corner", at));
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json s = r.json();
  EXPECT_EQ(s["edits"], 1);
  EXPECT_EQ(s["user_corners"], 1);
  EXPECT_EQ(s["revision"], 1);
  EXPECT_EQ(s["history"]["can_undo"], true);
  EXPECT_NE(get("/api/layout.json").body, before);
  const nlohmann::json l = test::layout_document(api_);
  ASSERT_EQ(l["user_corners"].size(), 1u);
  const nlohmann::json& uc = l["user_corners"][0];
  EXPECT_LT((Vec3(uc["at"][0], uc["at"][1], uc["at"][2]) - at).norm(), 1e-3);
  // The user corner's layout corner is flagged.
  bool flagged = false;
  for (const auto& c : l["corners"])
    if (c["id"] == uc["corner"]) flagged = c["user"];
  EXPECT_TRUE(flagged);
}

TEST_F(ViewApiTest, adding_a_corner_rebuilds_only_its_patches_and_keeps_earlier_edits) {
  // A merge first, then a corner away from it.
  const auto [a, b] = triangle_and_neighbour(test::layout_document(api_));
  ASSERT_GE(a, 0);
  ASSERT_EQ(edit({{"op", "merge"}, {"patches", {a, b}}}).status, 200);
  const nlohmann::json before = nlohmann::json::parse(get("/api/layout.json").body);
  const ApiResponse r = edit(test::point_op("add_corner", -above(0)));
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json applied = r.json()["applied"];
  ASSERT_EQ(applied["whole"], false) << applied.dump();
  const auto replaced = applied["replaced"].get<std::vector<std::int32_t>>(), rebuilt = applied["rebuilt"].get<std::vector<std::int32_t>>();
  ASSERT_FALSE(replaced.empty());
  EXPECT_GE(rebuilt.size(), 3u);
  const nlohmann::json after = nlohmann::json::parse(get("/api/layout.json").body);
  std::map<std::int32_t, nlohmann::json> sides_after;
  for (const auto& p : after["patches"]) sides_after[p["id"]] = p["sides"];
  std::size_t kept = 0;
  for (const auto& p : before["patches"]) {
    if (!p.contains("sides") || std::find(replaced.begin(), replaced.end(), p["id"].get<std::int32_t>()) != replaced.end()) continue;
    EXPECT_EQ(sides_after[p["id"]], p["sides"]) << "patch " << p["id"];
    ++kept;
  }
  EXPECT_GT(kept, 0u);
  // The merged quad is among the kept patches unless the corner took it.
  if (std::find(replaced.begin(), replaced.end(), a) == replaced.end()) {
    EXPECT_EQ(sides_after[a].size(), 4u);
  }
  // The edit script records both (ViewOps replays such a script with the command).
  const nlohmann::json script = nlohmann::json::parse(get("/api/edits.json").body);
  ASSERT_EQ(script["edits"].size(), 2u);
  EXPECT_EQ(script["edits"][1]["op"], "add_corner");
}

TEST_F(ViewApiTest, malformed_requests_are_400_and_change_nothing) {
  const nlohmann::json before = session();
  expect_error(post("/api/edit", "{\"op\": \"add_corner\", "), 400, "malformed JSON");
  expect_error(post("/api/edit", "not json"), 400, "malformed JSON");
  expect_error(post("/api/edit", "[1, 2]"), 400, "JSON object");
  expect_error(post("/api/edit", "{}"), 400, "\"op\"");
  expect_error(post("/api/edit", "{\"op\": 3}"), 400, "\"op\"");
  expect_error(post("/api/edit", "{\"op\": \"add_corner\", \"at\": [1, 2]}"), 400, "\"at\" must be a position [x, y, z]");
  expect_error(post("/api/edit", ""), 400, "JSON object");
  EXPECT_EQ(session(), before);
}

TEST_F(ViewApiTest, refused_edits_are_422_with_the_reason_and_change_nothing) {
  ASSERT_EQ(edit(test::point_op("add_corner", above(0))).status, 200);
  const nlohmann::json before = session();
  const std::string layout = get("/api/layout.json").body;
  expect_error(edit({{"op", "frobnicate"}}), 422, "unknown operation \"frobnicate\"");
  expect_error(edit(test::point_op("add_corner", Vec3(5, 5, 5))), 422, "farther than the tolerance");
  expect_error(edit(test::point_op("remove_corner", above(40))), 422, "no user corner near");
  // Two user corners on one face.
  expect_error(edit(test::point_op("add_corner", above(0))), 422, "both on");
  EXPECT_EQ(session(), before);
  EXPECT_EQ(get("/api/layout.json").body, layout);
}

TEST_F(ViewApiTest, post_bodies_must_be_json) {
  expect_error(post("/api/edit", test::point_op("add_corner", above(0)).dump(), "text/plain"), 415, "application/json");
  expect_error(post("/api/undo", "", ""), 415, "application/json");
  EXPECT_EQ(post("/api/edit", test::point_op("add_corner", above(0)).dump(), "application/json; charset=utf-8").status, 200);
}

TEST_F(ViewApiTest, undo_and_redo) {
  expect_error(post("/api/undo", ""), 409, "nothing to undo");
  expect_error(post("/api/redo", ""), 409, "nothing to redo");
  const std::string start = get("/api/layout.json").body;
  ASSERT_EQ(edit(test::point_op("add_corner", above(0))).status, 200);
  const std::string edited = get("/api/layout.json").body;
  ApiResponse r = post("/api/undo", "");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["history"]["can_redo"], true);
  EXPECT_EQ(get("/api/layout.json").body, start);
  r = post("/api/redo", "{}");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(get("/api/layout.json").body, edited);
  EXPECT_EQ(r.json()["revision"], 3);
}

TEST_F(ViewApiTest, layout_download_reads_back_as_the_session_s_layout) {
  ASSERT_EQ(edit(test::point_op("add_corner", above(3))).status, 200);
  const ApiResponse r = get("/api/layout.json");
  ASSERT_EQ(r.status, 200);
  bool attachment = false;
  for (const auto& [name, value] : r.headers) attachment |= name == "Content-Disposition" && value.find("layout.json") != std::string::npos;
  EXPECT_TRUE(attachment);
  const PatchLayout back = layout_from_json(r.json(), mesh_, "download");
  EXPECT_EQ(layout_to_text(back), r.body);
}

TEST_F(ViewApiTest, edit_script_download_lists_the_ops_so_far) {
  const nlohmann::json op = test::point_op("add_corner", above(3));
  ASSERT_EQ(edit(op).status, 200);
  const nlohmann::json script = get("/api/edits.json").json();
  EXPECT_EQ(script["format"], "meshfit-edits/1");
  EXPECT_EQ(script["edits"], nlohmann::json::array({op}));
  ASSERT_EQ(post("/api/undo", "").status, 200);
  EXPECT_TRUE(get("/api/edits.json").json()["edits"].empty());
}

TEST_F(ViewApiTest, only_its_own_routes_are_served) {
  const ApiResponse page = get("/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(page.body, "<!doctype html><title>t</title>");
  EXPECT_EQ(get("/main.js").content_type, "application/javascript; charset=utf-8");
  for (const char* path : {"/index.html", "/../etc/passwd", "/main.js/..", "//main.js", "/api", "/api/sessions", "/etc/passwd", "/%2e%2e/x"})
    expect_error(get(path), 404, "no route");
  expect_error(get("/api/edit"), 405, "only POST");
  expect_error(post("/", "{}"), 405, "only GET");
  expect_error(post("/api/layout", "{}"), 405, "only GET");
  expect_error(api_.handle({"DELETE", "/api/session", "", "", ""}), 405, "only GET");
  expect_error(api_.handle({"PUT", "/nowhere", "", "", ""}), 404, "no route");
  const auto headers = get("/api/session").headers;
  EXPECT_NE(std::find(headers.begin(), headers.end(), std::pair<std::string, std::string>("Cache-Control", "no-store")), headers.end());
}

class ViewApiLimitTest : public ViewApiTest {
 protected:
  ViewApiLimitTest() : ViewApiTest(test::with_max_body(200)) {}
};

TEST_F(ViewApiLimitTest, bodies_over_the_limit_are_413_and_change_nothing) {
  nlohmann::json op = test::point_op("add_corner", above(0));
  op["padding"] = std::string(300, 'x');
  expect_error(edit(op), 413, "larger than the limit of 200");
  EXPECT_EQ(session()["edits"], 0);
  op.erase("padding");
  EXPECT_EQ(edit(op).status, 200);
}

TEST_F(ViewApiTest, other_hosts_are_refused) {
  api_.set_allowed_hosts({"127.0.0.1:8123"});
  expect_error(api_.handle({"GET", "/api/session", "", "", "evil.example:8123"}), 403, "is not this server");
  EXPECT_EQ(api_.handle({"GET", "/api/session", "", "", "127.0.0.1:8123"}).status, 200);
}

TEST(ViewApi, a_refined_mesh_is_what_mesh_and_tiles_describe) {
  const auto input = test::shape_mesh(shapes::torus(40, 3));
  view::ViewApi api(view::ViewSession(input, {}), test::small_page());
  const nlohmann::json s = api.handle({"GET", "/api/session", "", "", ""}).json();
  EXPECT_EQ(s["mesh"]["refined"], true);
  EXPECT_NE(s["mesh"]["hash"], mesh_hash(*input));
  const nlohmann::json m = api.handle({"GET", "/api/mesh", "", "", ""}).json();
  EXPECT_EQ(m["hash"], s["mesh"]["hash"]);
  EXPECT_EQ(m["faces"], s["mesh"]["faces"]);
  EXPECT_GT(m["faces"].get<std::size_t>(), input->n_faces());
  const nlohmann::json t = api.handle({"GET", "/api/tiles", "", "", ""}).json();
  EXPECT_EQ(decode<std::int32_t>(t["face_tile"]).size(), m["faces"].get<std::size_t>());
}

TEST(ViewApi, without_tiles_the_tiles_route_says_why) {
  const view::ViewSession segmented = test::sphere_session();
  view::ViewApi api(view::ViewSession::from_layout(segmented.input_ptr(), segmented.current().layout), test::small_page());
  const ApiResponse r = api.handle({"GET", "/api/tiles", "", "", ""});
  EXPECT_EQ(r.status, 404);
  EXPECT_NE(r.json()["error"].get<std::string>().find("loaded from a file"), std::string::npos);
  EXPECT_TRUE(api.handle({"GET", "/api/session", "", "", ""}).json()["tiles"].is_null());
}

TEST(Base64, round_trips_every_length) {
  for (std::size_t n = 0; n < 10; ++n) {
    std::vector<std::uint8_t> bytes;
    for (std::size_t i = 0; i < n; ++i) bytes.push_back(static_cast<std::uint8_t>(37 * i + 250));
    const std::string text = view::base64_encode(bytes);
    EXPECT_EQ(text.size(), (n + 2) / 3 * 4);
    EXPECT_EQ(view::base64_decode(text), bytes);
  }
  EXPECT_EQ(view::base64_encode(std::vector<std::uint8_t>{'M', 'a', 'n'}), "TWFu");
  EXPECT_EQ(view::base64_encode(std::vector<std::uint8_t>{'M'}), "TQ==");
  EXPECT_THROW(view::base64_decode("abc"), InvalidInputError);
  EXPECT_THROW(view::base64_decode("ab!d"), InvalidInputError);
}

TEST(WebAssets, the_page_loads_from_the_web_folder_and_missing_files_say_how_to_get_them) {
  const view::WebAssets assets = view::WebAssets::load(view::default_web_dir());
  ASSERT_NE(assets.find("/"), nullptr);
  EXPECT_NE(assets.find("/")->body.find("/main.js"), std::string::npos);
  ASSERT_NE(assets.find("/vendor/three.module.js"), nullptr);
  EXPECT_GT(assets.find("/vendor/three.module.js")->body.size(), 100000u);
  EXPECT_EQ(assets.find("/index.html"), nullptr);
  // Every module the page imports is served.
  for (const char* route : {"/main.js", "/api.js", "/scene.js", "/tools.js", "/panel.js", "/lines.js", "/materials.js", "/style.css", "/vendor/OrbitControls.js"})
    EXPECT_NE(assets.find(route), nullptr) << route;
  // The page's modules import each other by these relative paths.
  EXPECT_NE(assets.find("/scene.js")->body.find("from './lines.js'"), std::string::npos);
  EXPECT_NE(assets.find("/lines.js")->body.find("from './materials.js'"), std::string::npos);

  test::TempDir dir;
  try {
    view::WebAssets::load(dir.path());
    FAIL() << "loaded from an empty folder";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("index.html"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace meshfit
