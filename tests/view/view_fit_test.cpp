// The viewer's fit routes: POST /api/fit with options, the summary and per-patch statistics, the
// surfaces with their per-vertex deviation, reuse of an unchanged fit, staleness after an edit,
// the STEP and IGES downloads read back by OpenCASCADE, bad requests, and the partial refit after
// an edit (only the changed patches fitted, the others kept bitwise).

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include <gtest/gtest.h>

#include "meshfit/export/brep_shape.h"
#include "meshfit/fit/deviation.h"
#include "meshfit/export/read_cad.h"
#include "support/test_support.h"
#include "corner_move.h"
#include "meshfit/layout/merge_patches.h"
#include "view_test_util.h"

namespace meshfit {
namespace {

using view::ApiResponse;

using test::decode;

// A downloaded STEP or IGES file (by `file`'s extension) of the fit `fit` (its GET /api/fit) of
// `mesh` (closed), read back: valid, one face per patch, a solid whose one closed shell has no free
// edges as read (the faces share their edges), its faces within the fit's deviation of the
// vertices (and not much nearer: they are the surfaces).
void expect_reads_back(const std::filesystem::path& file, const std::string& bytes, const SurfaceMesh& mesh, const nlohmann::json& fit) {
  test::write_file(file, bytes);
  const BrepShape shape = read_cad(file);
  const ShapeSummary s = summarize_shape(shape);
  SCOPED_TRACE(file.filename().string());
  EXPECT_TRUE(s.valid) << s.check_message;
  EXPECT_EQ(s.faces, fit["patches"].get<std::size_t>());
  if (file.extension() == ".step") {
    EXPECT_EQ(bytes.rfind("ISO-10303-21", 0), 0u);
  }
  EXPECT_EQ(s.solids, 1u);
  EXPECT_EQ(s.shells, 1u);
  EXPECT_EQ(s.closed_shells, 1u);
  EXPECT_EQ(s.free_edges, 0u);
  const std::vector<Vec3> points(mesh.positions().begin(), mesh.positions().end());
  double max = 0;
  for (const double d : distances_to_faces(shape, points)) max = std::max(max, d);
  EXPECT_LE(max, fit["deviation"]["max"].get<double>() + 1e-9);
  EXPECT_GT(max, 0.9 * fit["deviation"]["max"].get<double>());
}

class ViewFitTest : public ::testing::Test {
 protected:
  explicit ViewFitTest(view::ApiOptions options = {})
      : mesh_(test::shape_mesh(shapes::icosphere(3))), api_(view::ViewSession(mesh_, {}), test::small_page(), options) {}

  ApiResponse get(const std::string& path) { return api_.handle({"GET", path, "", "", ""}); }
  ApiResponse post(const std::string& path, const std::string& body) { return api_.handle({"POST", path, body, "application/json", ""}); }
  ApiResponse fit(const nlohmann::json& options) { return test::fit_and_wait(api_, options.dump()); }

  static void expect_error(const ApiResponse& r, int status, const std::string& words) {
    EXPECT_EQ(r.status, status) << r.body;
    EXPECT_NE(r.json()["error"].get<std::string>().find(words), std::string::npos) << r.body;
  }

  std::shared_ptr<const SurfaceMesh> mesh_;
  view::ViewApi api_;
};

TEST_F(ViewFitTest, before_a_fit_there_is_nothing_to_show_or_download) {
  expect_error(get("/api/fit"), 404, "no fit yet");
  expect_error(get("/api/fit/surface"), 404, "no fit yet");
  expect_error(get("/api/fit.step"), 404, "no fit yet");
  expect_error(get("/api/fit.iges"), 404, "no fit yet");
  EXPECT_TRUE(get("/api/session").json()["fit"].is_null());
}

TEST_F(ViewFitTest, a_fit_reports_every_patch_and_its_deviation) {
  // Given the sphere's layout (with triangles), when it is fitted with 6 control points,
  const ApiResponse r = fit({{"control_points", 6}});
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json f = r.json();
  // then every quad patch of the fitted layout has statistics, all of them were fitted, the
  // network is C0 and the statistics agree with the overall deviation.
  EXPECT_EQ(f["control_points"], 6);
  EXPECT_FALSE(f["stale"].get<bool>());
  const std::size_t patches = f["patches"].get<std::size_t>();
  ASSERT_GE(patches, 3u);
  EXPECT_EQ(f["refitted"].get<std::size_t>(), patches);
  ASSERT_EQ(f["per_patch"].size(), patches);
  EXPECT_EQ(f["c0_gap"].get<double>(), 0.0);
  double bulge = 0;
  for (const auto& p : f["per_patch"]) {
    EXPECT_GT(p["points"].get<std::size_t>(), 0u);
    EXPECT_GE(p["max"].get<double>(), p["rms"].get<double>());
    EXPECT_GE(p["rms"].get<double>(), 0.0);
    bulge = std::max(bulge, p["surface_to_mesh_max"].get<double>());
  }
  // and the other way, the surfaces sampled against the mesh: the largest of the patches'.
  EXPECT_GT(bulge, 0.0);
  EXPECT_EQ(f["surface_to_mesh"]["max"].get<double>(), bulge);
  EXPECT_EQ(f["per_patch"][f["surface_to_mesh"]["worst_patch"].get<std::size_t>()]["surface_to_mesh_max"].get<double>(), bulge);
  EXPECT_LT(f["surface_to_mesh"]["max_relative"].get<double>(), 0.05);
  const double max = f["deviation"]["max"].get<double>();
  EXPECT_GT(max, 0.0);
  EXPECT_LT(max, 0.05);  // a unit sphere with 6 x 6 control points per quad
  EXPECT_EQ(f["deviation"]["vertices"], mesh_->n_vertices());
  EXPECT_EQ(get("/api/fit").json(), f);
  EXPECT_EQ(get("/api/session").json()["fit"]["stale"], false);

  // The surfaces at the mesh's vertices: each vertex's point on the surfaces is its deviation away.
  const nlohmann::json s = get("/api/fit/surface").json();
  const std::vector<float> positions = decode<float>(s["positions"]);
  const std::vector<float> deviation = decode<float>(s["deviation"]);
  const std::vector<std::uint32_t> triangles = decode<std::uint32_t>(s["triangles"]);
  const std::vector<std::int32_t> face_patch = decode<std::int32_t>(s["face_patch"]);
  ASSERT_EQ(positions.size(), 3 * deviation.size());
  ASSERT_GE(deviation.size(), mesh_->n_vertices());
  EXPECT_EQ(triangles.size(), 3 * face_patch.size());
  for (const std::uint32_t v : triangles) EXPECT_LT(v, deviation.size());
  for (const std::int32_t p : face_patch) EXPECT_TRUE(p >= 0 && static_cast<std::size_t>(p) < patches);
  // The mesh's own vertices come first (the cut mesh adds vertices where curves cross faces).
  double largest_of_mesh = 0, largest = 0;
  for (std::size_t v = 0; v < mesh_->n_vertices(); ++v) {
    const Vec3 on(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
    EXPECT_NEAR((on - mesh_->position(Vertex(v))).norm(), deviation[v], 1e-5) << v;
    largest_of_mesh = std::max(largest_of_mesh, static_cast<double>(deviation[v]));
  }
  for (const float d : deviation) largest = std::max(largest, static_cast<double>(d));
  EXPECT_NEAR(largest_of_mesh, max, 1e-6);
  EXPECT_NEAR(s["scale"].get<double>(), largest, 1e-6);  // the colour scale: the largest deviation shown
}

TEST_F(ViewFitTest, the_edges_between_fitted_patches_outline_each_of_them) {
  // The page draws the fitted quads' boundaries as the edges of the fitted surfaces' mesh between
  // triangles of two fitted patches: around every fitted patch they close up (each vertex on them
  // has an even number of them), and a patch's triangles are one piece inside them.
  ASSERT_EQ(fit({{"control_points", 5}}).status, 200);
  const nlohmann::json s = get("/api/fit/surface").json();
  const std::vector<std::uint32_t> tri = test::decode<std::uint32_t>(s["triangles"]);
  const std::vector<std::int32_t> face_patch = test::decode<std::int32_t>(s["face_patch"]);
  const std::size_t n_faces = tri.size() / 3;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> faces_of_edge;
  for (std::size_t f = 0; f < n_faces; ++f)
    for (std::size_t k = 0; k < 3; ++k) faces_of_edge[std::minmax(tri[3 * f + k], tri[3 * f + (k + 1) % 3])].push_back(f);
  const std::int32_t n_patches = get("/api/fit").json()["patches"].get<std::int32_t>();
  // Per patch, the number of its boundary edges at each vertex; and its faces joined across inner edges.
  std::vector<std::map<std::uint32_t, int>> degree(static_cast<std::size_t>(n_patches));
  std::vector<std::size_t> piece(n_faces);
  for (std::size_t f = 0; f < n_faces; ++f) piece[f] = f;
  const auto root = [&](std::size_t f) {
    while (piece[f] != f) f = piece[f] = piece[piece[f]];
    return f;
  };
  for (const auto& [e, faces] : faces_of_edge) {
    ASSERT_EQ(faces.size(), 2u) << "the sphere's mesh is closed";
    const std::int32_t p = face_patch[faces[0]], q = face_patch[faces[1]];
    ASSERT_TRUE(p >= 0 && p < n_patches && q >= 0 && q < n_patches);
    if (p == q) {
      piece[root(faces[0])] = root(faces[1]);
      continue;
    }
    for (const std::int32_t side : {p, q}) {
      ++degree[static_cast<std::size_t>(side)][e.first];
      ++degree[static_cast<std::size_t>(side)][e.second];
    }
  }
  std::vector<std::set<std::size_t>> pieces(static_cast<std::size_t>(n_patches));
  for (std::size_t f = 0; f < n_faces; ++f) pieces[static_cast<std::size_t>(face_patch[f])].insert(root(f));
  for (std::size_t p = 0; p < degree.size(); ++p) {
    EXPECT_GE(degree[p].size(), 4u) << "patch " << p << " has an outline";
    for (const auto& [v, n] : degree[p]) EXPECT_EQ(n % 2, 0) << "patch " << p << ", vertex " << v;
    EXPECT_EQ(pieces[p].size(), 1u) << "patch " << p;
  }
}

TEST_F(ViewFitTest, an_unchanged_layout_reuses_the_fit_and_an_edit_makes_it_stale) {
  const nlohmann::json first = fit({{"control_points", 5}}).json();
  // Fitting again with the same options reuses it whole, with the same numbers.
  const nlohmann::json again = fit({{"control_points", 5}}).json();
  EXPECT_EQ(again["refitted"], 0);
  EXPECT_EQ(again["per_patch"], first["per_patch"]);
  EXPECT_EQ(again["deviation"], first["deviation"]);
  // Other options: fitted again.
  const nlohmann::json six = fit({{"control_points", 6}}).json();
  EXPECT_EQ(six["refitted"], six["patches"]);
  EXPECT_LT(six["deviation"]["rms"].get<double>(), first["deviation"]["rms"].get<double>());

  // An edit: the fit is stale, and its files are not offered.
  ASSERT_EQ(post("/api/edit", test::point_op("add_corner", 1.0005 * mesh_->position(Vertex(3))).dump()).status, 200);
  EXPECT_TRUE(get("/api/fit").json()["stale"].get<bool>());
  EXPECT_TRUE(get("/api/session").json()["fit"]["stale"].get<bool>());
  expect_error(get("/api/fit.step"), 409, "fit again");
  // Undo: the fitted state is current again.
  ASSERT_EQ(post("/api/undo", "").status, 200);
  EXPECT_FALSE(get("/api/fit").json()["stale"].get<bool>());
  EXPECT_EQ(get("/api/fit.step").status, 200);
}

TEST_F(ViewFitTest, the_parameter_corrections_are_an_option_of_the_fit) {
  // None: the fit at the initial parameters.
  const nlohmann::json none = fit({{"control_points", 5}, {"corrections", 0}}).json();
  EXPECT_EQ(none["corrections"].get<int>(), 0);
  EXPECT_EQ(none["options"]["corrections"].get<int>(), 0);
  EXPECT_EQ(none["refitted"], none["patches"]);
  // The default (20 at most) corrects, and is another option: fitted again, closer.
  const nlohmann::json corrected = fit({{"control_points", 5}}).json();
  EXPECT_EQ(corrected["options"]["corrections"].get<int>(), FitOptions{}.max_corrections);
  EXPECT_GT(corrected["corrections"].get<int>(), 0);
  EXPECT_EQ(corrected["refitted"], corrected["patches"]);
  EXPECT_LT(corrected["deviation"]["rms"].get<double>(), none["deviation"]["rms"].get<double>());
  // At most two.
  const nlohmann::json two = fit({{"control_points", 5}, {"corrections", 2}}).json();
  EXPECT_GE(two["corrections"].get<int>(), 1);
  EXPECT_LE(two["corrections"].get<int>(), 2);
}

TEST_F(ViewFitTest, the_relaxation_of_the_corrections_is_an_option_of_the_fit) {
  const nlohmann::json plain = fit({{"control_points", 5}, {"corrections", 6}}).json();
  EXPECT_EQ(plain["options"]["relaxation"].get<double>(), 1.0);
  const nlohmann::json relaxed = fit({{"control_points", 5}, {"corrections", 6}, {"relaxation", 1.8}}).json();
  EXPECT_EQ(relaxed["options"]["relaxation"].get<double>(), 1.8);
  EXPECT_EQ(relaxed["relaxation_retries"].get<int>(), 0);
  EXPECT_EQ(relaxed["refitted"], relaxed["patches"]);  // another option: every patch fitted again
  EXPECT_LT(relaxed["deviation"]["rms"].get<double>(), plain["deviation"]["rms"].get<double>());
}

TEST(ViewFitFairness, rounds_are_an_option_of_the_fit_that_stiffens_bulging_patches_and_keeps_the_best_round) {
  // A torus of 64 x 24 with 8 control points bulges between its fitting points (surface -> mesh over
  // twice mesh -> surface on some patches); the sphere of the other tests does not, so it would run no round.
  const auto mesh = test::shape_mesh(shapes::torus(64, 24));
  view::ViewApi api(view::ViewSession(mesh, {}), test::small_page(), {});
  const nlohmann::json plain = test::fit_and_wait(api, R"({"control_points": 8})").json();
  EXPECT_EQ(plain["options"]["fairness_rounds"].get<int>(), 0);
  EXPECT_EQ(plain["fairness"]["rounds"].get<int>(), 0);
  EXPECT_EQ(plain["fairness"]["raised_patches"].get<int>(), 0);
  const nlohmann::json fair = test::fit_and_wait(api, R"({"control_points": 8, "fairness_rounds": 3})").json();
  EXPECT_EQ(fair["options"]["fairness_rounds"].get<int>(), 3);
  EXPECT_EQ(fair["refitted"], fair["patches"]);  // another option: every patch fitted again
  EXPECT_EQ(fair["fairness"]["rounds"].get<int>(), 3);
  EXPECT_GT(fair["fairness"]["raised_patches"].get<int>(), 0);
  EXPECT_GE(fair["fairness"]["kept"].get<int>(), 1);
  EXPECT_LE(fair["fairness"]["kept"].get<int>(), fair["fairness"]["rounds"].get<int>());
  // The round kept is the one whose larger direction of the deviation is least; a round other than the
  // plain fit is kept only when it is better.
  const auto larger = [](const nlohmann::json& f) {
    return std::max(f["deviation"]["max"].get<double>(), f["surface_to_mesh"]["max"].get<double>());
  };
  EXPECT_LT(larger(fair), larger(plain));
}

TEST_F(ViewFitTest, step_and_iges_downloads_read_back_as_one_face_per_patch) {
  const nlohmann::json f = fit({{"control_points", 5}}).json();
  test::TempDir dir;
  for (const char* ext : {"step", "iges"}) {
    SCOPED_TRACE(ext);
    const ApiResponse r = get(std::string("/api/fit.") + ext);
    ASSERT_EQ(r.status, 200) << r.body;
    bool attachment = false;
    for (const auto& [name, value] : r.headers) attachment |= name == "Content-Disposition" && value.find(std::string("fit.") + ext) != std::string::npos;
    EXPECT_TRUE(attachment);
    expect_reads_back(dir / (std::string("download.") + ext), r.body, *mesh_, f);
  }
}

TEST_F(ViewFitTest, bad_fit_requests_are_refused_and_change_nothing) {
  expect_error(post("/api/fit", "{\"control_points\": 6"), 400, "malformed JSON");
  expect_error(post("/api/fit", "[6]"), 400, "JSON object");
  expect_error(fit({{"control_points", 2}}), 400, "control_points");
  expect_error(fit({{"control_points", 6.5}}), 400, "control_points");
  expect_error(fit({{"control_points", "8"}}), 400, "control_points");
  expect_error(fit({{"tolerance", -1}}), 400, "tolerance");
  expect_error(fit({{"tolerance", "small"}}), 400, "tolerance");
  expect_error(fit({{"smoothing", -1}}), 400, "smoothing");
  expect_error(fit({{"fairness_rounds", -1}}), 400, "fairness_rounds");
  expect_error(fit({{"fairness_rounds", 101}}), 400, "fairness_rounds");
  expect_error(fit({{"fairness_rounds", 1.5}}), 400, "fairness_rounds");
  expect_error(fit({{"parametrization", "spectral"}}), 400, "parametrization");
  expect_error(fit({{"corrections", -1}}), 400, "corrections");
  expect_error(fit({{"corrections", 2.5}}), 400, "corrections");
  expect_error(fit({{"corrections", "3"}}), 400, "corrections");
  expect_error(fit({{"corrections", 1001}}), 400, "corrections");
  expect_error(fit({{"relaxation", 0.5}}), 400, "relaxation");
  expect_error(fit({{"relaxation", 2.5}}), 400, "relaxation");
  expect_error(fit({{"relaxation", "1.5"}}), 400, "relaxation");
  expect_error(fit({{"walk", 1}}), 400, "walk");
  expect_error(fit({{"walk", "no"}}), 400, "walk");
  expect_error(fit({{"knots", 3}}), 400, "unknown option \"knots\"");
  expect_error(api_.handle({"POST", "/api/fit", "{}", "text/plain", ""}), 415, "application/json");
  expect_error(api_.handle({"POST", "/api/fit.step", "", "application/json", ""}), 405, "only GET");
  expect_error(api_.handle({"PUT", "/api/fit", "{}", "application/json", ""}), 405, "");
  expect_error(get("/api/fit"), 404, "no fit yet");
  // An empty body is the default options.
  EXPECT_EQ(test::fit_and_wait(api_, "").status, 200);
}

TEST_F(ViewFitTest, a_tolerance_raises_the_control_points_until_it_is_met) {
  const ApiResponse r = fit({{"control_points", 4}, {"tolerance", 2e-3}, {"max_control_points", 16}});
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json f = r.json();
  EXPECT_GT(f["control_points"].get<int>(), 4);
  EXPECT_TRUE(f["tolerance_met"].get<bool>());
  EXPECT_NEAR(f["tolerance"].get<double>(), 2e-3 * f["diagonal"].get<double>(), 1e-12);
  // The vertices are among the fitted points, measured with a denser start search: not farther.
  EXPECT_LE(f["deviation"]["max_relative"].get<double>(), 2e-3 * 1.01);
}

// The sphere in about 20 patches (tiles of at most a tenth of the diagonal, as `meshfit view` segments).
SegmentLayoutOptions small_patches() {
  SegmentLayoutOptions o;
  o.tiles.tiles.max_tile_radius = 0.1;
  o.tiles.tiles.min_tile_faces = 200;
  return o;
}

// The side chains of a fitted patch as positions, side 0 from corner 0.
std::vector<Vec3> side_positions(const view::ViewFit& fit, std::size_t p) {
  std::vector<Vec3> out;
  for (int k = 0; k < 4; ++k)
    for (const Vertex v : side_vertices(fit.input, p, k)) out.push_back(fit.cut.mesh.position(v));
  return out;
}

TEST(ViewRefit, an_edit_refits_only_the_changed_patches_and_keeps_the_others_bitwise) {
  // Given a fitted sphere with many patches,
  const auto mesh = test::shape_mesh(shapes::icosphere(4));
  view::ViewSession session(mesh, {}, small_patches());
  const view::ViewFitOptions options{.control_points = 6};
  const auto before = view::fit_view(session.current_ptr(), options);
  // when a corner moves and the layout is fitted again,
  const auto move = test::corner_move(session);
  ASSERT_TRUE(move);
  session.apply(*move);
  const auto after = view::fit_view(session.current_ptr(), options, before.get());
  const std::size_t patches = after->input.n_patches();
  // then fewer patches than there are were refitted,
  EXPECT_GT(after->refitted, 0u);
  EXPECT_LT(after->refitted, patches);
  // each patch with the sides of a patch before (and so its faces, on this mesh) has that patch's
  // surface bitwise, and every other patch was refitted,
  std::size_t kept = 0;
  for (std::size_t p = 0; p < patches; ++p)
    for (std::size_t q = 0; q < before->input.n_patches(); ++q) {
      if (side_positions(*after, p) != side_positions(*before, q)) continue;
      ++kept;
      EXPECT_EQ(after->result.network.patches[p].control_points(), before->result.network.patches[q].control_points()) << "patch " << p;
    }
  EXPECT_EQ(kept + after->refitted, patches);
  // the network is consistent (shared unknowns, curves) and C0,
  const PatchNetwork& net = after->result.network;
  for (std::size_t p = 0; p < patches; ++p)
    for (std::size_t a = 0; a < net.patches[p].control_points().size(); ++a)
      ASSERT_EQ(net.patches[p].control_points()[a], net.unknowns[static_cast<std::size_t>(net.map.patch[p][a])]);
  EXPECT_EQ(after->result.report.c0_gap, 0.0);
  EXPECT_EQ(network_c0_gap(net, after->input), 0.0);
  // the deviation is what vertex_closest_points gives on the whole network, bitwise,
  const std::vector<VertexClosestPoint> closest = vertex_closest_points(after->cut.mesh, after->input, net);
  ASSERT_EQ(after->closest.size(), closest.size());
  for (std::size_t v = 0; v < closest.size(); ++v) {
    EXPECT_EQ(after->closest[v].closest.distance, closest[v].closest.distance) << v;
    EXPECT_EQ(after->closest[v].closest.point, closest[v].closest.point) << v;
  }
  // and compared with a full fit of the same layout: the same points, an error within a factor.
  const auto full = view::fit_view(session.current_ptr(), options);
  EXPECT_EQ(full->refitted, patches);
  const FitReport& r = after->result.report;
  const FitReport& f = full->result.report;
  EXPECT_EQ(r.n_points, f.n_points);
  for (std::size_t p = 0; p < patches; ++p) EXPECT_EQ(r.patches[p].n_points, f.patches[p].n_points) << p;
  EXPECT_LT(r.max_distance, 1.5 * f.max_distance);
  EXPECT_LT(r.rms_distance, 1.2 * f.rms_distance);
  EXPECT_LT(after->deviation.max, 1.5 * full->deviation.max);
  EXPECT_LT(after->deviation.rms, 1.2 * full->deviation.rms);
  EXPECT_GT(r.max_distance, 0.0);
}

TEST(ViewRefit, triangles_are_paired_as_in_the_previous_fit) {
  // Given a session layout with triangles (each fit quadrangulates a copy) and a fit of it,
  const auto mesh = test::shape_mesh(shapes::icosphere(4));
  view::ViewSession session(mesh, {}, small_patches());
  const PatchLayout& layout = session.current().layout;
  const view::ViewFitOptions options{.control_points = 6};
  const auto before = view::fit_view(session.current_ptr(), options);
  ASSERT_FALSE(before->merged_paths.empty());
  const auto contains = [](const std::vector<std::vector<Vec3>>& paths, const std::vector<Vec3>& path) {
    return std::find(paths.begin(), paths.end(), path) != paths.end();
  };
  // and a curve between two triangles that the shape-scored pairing does not merge across,
  std::optional<CurveId> other;
  for (std::size_t k = 0; k < layout.curves().size() && !other; ++k) {
    const Curve& c = layout.curves()[k];
    if (!c.alive || c.on_mesh_boundary() || !layout.patch(c.left).is_triangle() || !layout.patch(c.right).is_triangle()) continue;
    if (detail::shared_curves(layout, c.left, c.right).size() == 1 && !contains(before->merged_paths, curve_positions(layout, CurveId(k))))
      other = CurveId(k);
  }
  ASSERT_TRUE(other);
  // when a previous fit had paired that curve's triangles, the fit pairs them too.
  // (The hinted previous fit's quads text is cleared so that it is not reused whole.)
  view::ViewFit hinted = *before;
  hinted.merged_paths = {curve_positions(layout, *other)};
  hinted.quads_text.clear();
  const auto again = view::fit_view(session.current_ptr(), options, &hinted);
  EXPECT_TRUE(contains(again->merged_paths, curve_positions(layout, *other)));
  EXPECT_NE(again->quads_text, before->quads_text);

  // After a corner move fitted with the first fit as the previous one, every pair of the first
  // fit whose curve is still there is paired again (on this mesh the shape-scored pairing would
  // keep them too), and only patches near the edit are refitted.
  const auto move = test::corner_move(session);
  ASSERT_TRUE(move);
  session.apply(*move);
  const auto after = view::fit_view(session.current_ptr(), options, before.get());
  const PatchLayout& edited = session.current().layout;
  std::size_t kept = 0;
  for (const auto& path : before->merged_paths) {
    bool there = false;
    for (std::size_t k = 0; k < edited.curves().size() && !there; ++k) there = edited.curves()[k].alive && curve_positions(edited, CurveId(k)) == path;
    if (!there) continue;
    EXPECT_TRUE(contains(after->merged_paths, path));
    ++kept;
  }
  EXPECT_GT(kept, 0u);
  EXPECT_LT(after->refitted, after->input.n_patches());
}

TEST(ViewRefit, other_options_or_most_patches_changed_fit_every_patch) {
  const auto mesh = test::shape_mesh(shapes::icosphere(4));
  view::ViewSession session(mesh, {}, small_patches());
  const auto before = view::fit_view(session.current_ptr(), {.control_points = 6});
  const auto move = test::corner_move(session);
  ASSERT_TRUE(move);
  session.apply(*move);
  // Other options: a full fit.
  const auto seven = view::fit_view(session.current_ptr(), {.control_points = 7}, before.get());
  EXPECT_EQ(seven->refitted, seven->input.n_patches());
  // In tolerance mode a partial fit keeps the previous n and meets the tolerance, or fits all.
  const view::ViewFitOptions tol{.control_points = 4, .tolerance = 2e-3, .max_control_points = 16};
  const auto first = view::fit_view(before->state, tol);
  const auto again = view::fit_view(session.current_ptr(), tol, first.get());
  EXPECT_TRUE(again->result.report.tolerance_met);
  EXPECT_LE(again->result.report.data_max_distance, *again->result.report.tolerance);
  EXPECT_LE(again->deviation.max, *again->result.report.tolerance);
  if (again->refitted < again->input.n_patches()) {
    EXPECT_EQ(again->result.report.control_points, first->result.report.control_points);
  }
}

TEST_F(ViewFitTest, after_an_edit_only_changed_patches_are_refitted_and_the_step_file_reads_back) {
  // Given a fitted sphere with many patches (the fixture's is too coarse),
  const auto mesh = test::shape_mesh(shapes::icosphere(4));
  view::ViewApi api(view::ViewSession(mesh, {}, small_patches()), test::small_page());
  auto handle = [&](const char* method, const std::string& path, const std::string& body) {
    return api.handle({method, path, body, "application/json", ""});
  };
  ASSERT_EQ(test::fit_and_wait(api, R"({"control_points": 6})").status, 200);
  const auto move = test::corner_move(view::ViewSession(mesh, {}, small_patches()));
  ASSERT_TRUE(move);
  ASSERT_EQ(handle("POST", "/api/edit", move->dump()).status, 200);
  // when it is fitted again,
  const ApiResponse r = test::fit_and_wait(api, R"({"control_points": 6})");
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json f = r.json();
  // then fewer patches than there are were refitted, the network is C0,
  const std::size_t patches = f["patches"].get<std::size_t>();
  EXPECT_GT(f["refitted"].get<std::size_t>(), 0u);
  EXPECT_LT(f["refitted"].get<std::size_t>(), patches);
  EXPECT_EQ(f["c0_gap"].get<double>(), 0.0);
  ASSERT_EQ(f["per_patch"].size(), patches);
  // and its STEP file reads back as a closed solid, one face per patch, the vertices within the
  // reported deviation of its faces.
  const ApiResponse step = handle("GET", "/api/fit.step", "");
  ASSERT_EQ(step.status, 200) << step.body;
  test::TempDir dir;
  expect_reads_back(dir / "refit.step", step.body, *mesh, f);
}

class ViewFitLimitTest : public ViewFitTest {
 protected:
  ViewFitLimitTest() : ViewFitTest(test::with_max_body(64)) {}
};

TEST_F(ViewFitLimitTest, oversized_fit_bodies_are_413) {
  expect_error(post("/api/fit", "{\"control_points\": 6, \"parametrization\": \"harmonic\", \"smoothing\": 0.00001}"), 413, "limit");
  expect_error(get("/api/fit"), 404, "no fit yet");
}

}  // namespace
}  // namespace meshfit
