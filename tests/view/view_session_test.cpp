// The viewer's session: segmenting, user-corner edits, refusals that change nothing, undo/redo,
// the edit script and its replay.

#include "viewer/view_session.h"

#include <gtest/gtest.h>

#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/mesh_hash.h"
#include "view_test_util.h"
#include "viewer/view_json.h"

namespace meshfit {
namespace {

using view::ViewSession;

// A point just off the sphere, above vertex 0 of the input.
Vec3 above_vertex(const ViewSession& s, std::size_t v, double lift = 1.0005) { return lift * s.input().position(Vertex(v)); }

// The session is exactly as it was: same state object, same history, same revision.
struct Snapshot {
  const view::ViewState* state;
  std::size_t size, position;
  std::uint64_t revision;
  explicit Snapshot(const ViewSession& s) : state(&s.current()), size(s.history_size()), position(s.history_position()), revision(s.revision()) {}
  void expect_same(const ViewSession& s) const {
    EXPECT_EQ(&s.current(), state);
    EXPECT_EQ(s.history_size(), size);
    EXPECT_EQ(s.history_position(), position);
    EXPECT_EQ(s.revision(), revision);
  }
};

TEST(ViewSession, starts_with_a_valid_segmentation_and_no_edits) {
  const ViewSession s = test::sphere_session();
  const view::ViewState& st = s.current();
  EXPECT_TRUE(validate_layout(st.layout, &st.cut).empty());
  ASSERT_TRUE(st.tiles);
  EXPECT_EQ(st.tiles->tile_of_face.size(), st.mesh->n_faces());
  EXPECT_EQ(st.mesh, s.input_ptr());
  EXPECT_EQ(st.mesh_hash, mesh_hash(s.input()));
  EXPECT_TRUE(st.ops.empty());
  EXPECT_FALSE(s.can_undo());
  EXPECT_FALSE(s.can_redo());
}

TEST(ViewSession, add_corner_puts_a_user_corner_near_the_point_and_rebuilds_only_its_patches) {
  ViewSession s = test::sphere_session();
  const view::ViewState& before = s.current();
  const std::string tiles = view::tiles_hash(before);
  const Vec3 at = above_vertex(s, 0);
  s.apply(test::point_op("add_corner", at));
  const view::ViewState& st = s.current();
  ASSERT_EQ(st.layout.user_corners.size(), 1u);
  // The stored point is on the surface, at the new corner, a vertex next to where it was put.
  const nlohmann::json& applied = st.applied;
  ASSERT_EQ(applied["whole"], false) << applied.dump();
  const CornerId c(applied["corner"].get<std::int32_t>());
  EXPECT_EQ(st.layout.user_corners[0], st.layout.corner(c).point.position(*st.mesh));
  EXPECT_LT((st.layout.user_corners[0] - s.input().position(Vertex(0))).norm(), 0.2);
  // The tiles are the segmentation's; the patches it did not take are as they were.
  EXPECT_EQ(view::tiles_hash(st), tiles);
  std::vector<std::int32_t> replaced = applied["replaced"].get<std::vector<std::int32_t>>();
  for (std::size_t p = 0; p < before.layout.patches().size(); ++p)
    if (std::find(replaced.begin(), replaced.end(), static_cast<std::int32_t>(p)) == replaced.end()) {
      EXPECT_EQ(st.layout.patches()[p].sides, before.layout.patches()[p].sides) << "patch " << p;
    }
  EXPECT_TRUE(validate_layout(st.layout, &st.cut).empty());
  EXPECT_EQ(st.ops.size(), 1u);
  EXPECT_TRUE(s.can_undo());
  EXPECT_EQ(s.revision(), 1u);
}

TEST(ViewSession, remove_corner_removes_the_nearest_user_corner) {
  ViewSession s = test::sphere_session();
  s.apply(test::point_op("add_corner", above_vertex(s, 0)));
  s.apply(test::point_op("add_corner", above_vertex(s, 5)));
  const Vec3 second = s.current().layout.user_corners[1];
  s.apply(test::point_op("remove_corner", s.current().layout.user_corners[0]));
  ASSERT_EQ(s.current().layout.user_corners.size(), 1u);
  EXPECT_EQ(s.current().layout.user_corners[0], second);
}

TEST(ViewSession, refused_edits_change_nothing_and_say_why) {
  ViewSession s = test::sphere_session();
  s.apply(test::point_op("add_corner", above_vertex(s, 0)));
  const Snapshot before(s);
  const auto refused = [&](const nlohmann::json& op, const char* words, bool malformed) {
    SCOPED_TRACE(op.dump());
    try {
      s.apply(op);
      ADD_FAILURE() << "not refused";
    } catch (const view::MalformedOp& e) {
      EXPECT_TRUE(malformed) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    } catch (const Error& e) {
      EXPECT_FALSE(malformed) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    before.expect_same(s);
  };
  refused(test::point_op("add_corner", Vec3(10, 10, 10)), "farther than the tolerance", false);
  refused(test::point_op("remove_corner", above_vertex(s, 30)), "no user corner", false);
  refused({{"op", "frobnicate"}}, "unknown operation \"frobnicate\" (known: add_corner, merge, move_corner, quadrangulate, remove_corner, replace_segment, reroute_curve, split)", false);
  refused(nlohmann::json::array({1, 2}), "JSON object", true);
  refused({{"at", {0, 0, 1}}}, "\"op\"", true);
  refused({{"op", "add_corner"}}, "missing \"at\"", true);
  refused({{"op", "add_corner"}, {"at", {0, 1}}}, "\"at\" must be a position [x, y, z]", true);
  refused({{"op", "add_corner"}, {"at", {0, "x", 1}}}, "\"at\"[1] must be a number", true);
}

TEST(ViewSession, removing_a_corner_the_segmentation_placed_names_it) {
  ViewSession s = test::sphere_session();
  const view::ViewState& st = s.current();
  const Vec3 p = st.layout.corners()[0].point.position(*st.mesh);
  try {
    s.apply(test::point_op("remove_corner", p));
    FAIL() << "removed an automatic corner";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("corner 0 was placed by the segmentation"), std::string::npos) << e.what();
  }
}

TEST(ViewSession, undo_and_redo_walk_the_history_and_a_new_edit_drops_the_undone_ones) {
  ViewSession s = test::sphere_session();
  const std::string start = layout_to_text(s.current().layout);
  s.apply(test::point_op("add_corner", above_vertex(s, 0)));
  const std::string one = layout_to_text(s.current().layout);
  s.apply(test::point_op("add_corner", above_vertex(s, 7)));
  const std::string two = layout_to_text(s.current().layout);
  EXPECT_NE(start, one);
  EXPECT_NE(one, two);

  s.undo();
  EXPECT_EQ(layout_to_text(s.current().layout), one);
  s.undo();
  EXPECT_EQ(layout_to_text(s.current().layout), start);
  EXPECT_FALSE(s.can_undo());
  EXPECT_THROW(s.undo(), InvalidInputError);
  s.redo();
  EXPECT_EQ(layout_to_text(s.current().layout), one);
  EXPECT_TRUE(s.can_redo());

  s.apply(test::point_op("add_corner", above_vertex(s, 11)));
  EXPECT_FALSE(s.can_redo());
  EXPECT_EQ(s.history_size(), 3u);
  EXPECT_THROW(s.redo(), InvalidInputError);
  EXPECT_EQ(s.current().layout.user_corners.size(), 2u);
}

TEST(ViewSession, the_edit_script_replayed_on_a_new_session_gives_the_same_layout) {
  ViewSession s = test::sphere_session();
  s.apply(test::point_op("add_corner", above_vertex(s, 0)));
  s.apply(test::point_op("add_corner", above_vertex(s, 9)));
  s.apply(test::point_op("add_corner", above_vertex(s, 20)));
  s.undo();  // the script holds the ops up to the current state only
  const nlohmann::json script = s.edit_script();
  EXPECT_EQ(script["format"], view::edits_format);
  ASSERT_EQ(script["edits"].size(), 2u);
  EXPECT_EQ(script["edits"][1]["op"], "add_corner");

  ViewSession replay(s.input_ptr(), {});
  for (const auto& op : script["edits"]) replay.apply(op);
  EXPECT_EQ(layout_to_text(replay.current().layout), layout_to_text(s.current().layout));
}

TEST(ViewSession, a_mesh_refined_by_the_segmentation_becomes_the_state_s_mesh) {
  // A torus three faces around is too thin: the segmentation refines it.
  const ViewSession s(test::shape_mesh(shapes::torus(40, 3)), {});
  const view::ViewState& st = s.current();
  EXPECT_NE(st.mesh, s.input_ptr());
  EXPECT_GT(st.mesh->n_faces(), s.input().n_faces());
  EXPECT_EQ(st.mesh_hash, mesh_hash(*st.mesh));
  EXPECT_NE(st.mesh_hash, mesh_hash(s.input()));
  EXPECT_FALSE(st.refined_because.empty());
  ASSERT_TRUE(st.tiles);
  EXPECT_EQ(st.tiles->tile_of_face.size(), st.mesh->n_faces());
  EXPECT_EQ(&st.layout.base(), st.mesh.get());
}

TEST(ViewSession, a_session_from_a_layout_has_no_tiles_and_edits_it_locally) {
  const ViewSession segmented = test::sphere_session();
  ViewSession s = ViewSession::from_layout(segmented.input_ptr(), segmented.current().layout);
  EXPECT_FALSE(s.current().tiles);
  EXPECT_EQ(layout_to_text(s.current().layout), layout_to_text(segmented.current().layout));
  s.apply(test::point_op("add_corner", above_vertex(s, 0)));
  EXPECT_EQ(s.current().applied["whole"], false);
  EXPECT_FALSE(s.current().tiles);
}

TEST(ViewSession, an_edit_that_segments_the_whole_mesh_again_brings_its_tiles) {
  // Two user corners; the second, moved away from its point, is removed by segmenting again
  // (edit_user_corners.h) with the first as a tile site.
  ViewSession s(test::shape_mesh(shapes::icosphere(5)), {});
  const std::string tiles = view::tiles_hash(s.current());
  s.apply(test::point_op("add_corner", above_vertex(s, 0)));
  s.apply(test::point_op("add_corner", above_vertex(s, 100)));
  ASSERT_EQ(s.current().applied["whole"], false);
  EXPECT_EQ(view::tiles_hash(s.current()), tiles);
  const CornerId c(s.current().applied["corner"].get<std::int32_t>());
  const PatchLayout& l = s.current().layout;
  CornerId other;
  for (const Curve& k : l.curves())
    if (k.alive && k.start == c) other = k.end;
  const Vec3 point = l.user_corners[1];
  const Vec3 to = ((2 * point + l.corner(other).point.position(*s.current().mesh)) / 3).normalized();
  s.apply({{"op", "move_corner"}, {"corner", c.value()}, {"to", {to.x(), to.y(), to.z()}}});
  s.apply(test::point_op("remove_corner", point));
  const view::ViewState& st = s.current();
  EXPECT_EQ(st.applied["whole"], true) << st.applied.dump();
  ASSERT_EQ(st.layout.user_corners.size(), 1u);
  ASSERT_TRUE(st.tiles);
  EXPECT_NE(view::tiles_hash(st), tiles);
  EXPECT_EQ(st.tiles->corners[0].reason, CornerReason::user);
  EXPECT_TRUE(validate_layout(st.layout, &st.cut).empty());
}

TEST(ViewSession, initial_corners_are_user_corners_on_the_surface) {
  const auto mesh = test::shape_mesh(shapes::icosphere(3));
  const ViewSession s(mesh, {CornerPoint{Vec3(0, 0, 1.0004), "test corner"}});
  ASSERT_EQ(s.current().layout.user_corners.size(), 1u);
  EXPECT_NEAR(s.current().layout.user_corners[0].z(), 1.0, 2e-2);
  EXPECT_EQ(s.current().tiles->corners[0].reason, CornerReason::user);
  EXPECT_TRUE(s.current().ops.empty());
}

}  // namespace
}  // namespace meshfit
