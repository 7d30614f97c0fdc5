#include "meshfit/layout/edit_user_corners.h"

#include <gtest/gtest.h>

#include "edit_test_util.h"
#include "meshfit/layout/edit_corner.h"

namespace meshfit {
namespace {

// The layout corner nearest to p, and its distance.
double nearest_corner_distance(const PatchLayout& l, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < l.corners().size(); ++c)
    if (l.corners()[c].alive) best = std::min(best, (l.base().position(test::corner_vertex(l, CornerId(c))) - p).norm());
  return best;
}

//! The live elements of `a` are those of `b` with the same ids and data (`a` may have more dead ones).
void expect_same_live(const PatchLayout& a, const PatchLayout& b) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < b.patches().size(); ++p) {
    if (!b.patches()[p].alive) continue;
    ++n;
    ASSERT_TRUE(a.patches()[p].alive) << "patch " << p;
    EXPECT_EQ(a.patches()[p].sides, b.patches()[p].sides) << "patch " << p;
    for (const PatchSide& s : b.patches()[p].sides) {
      const Curve &x = a.curve(s.curve), &y = b.curve(s.curve);
      EXPECT_EQ(x.start, y.start);
      EXPECT_EQ(x.end, y.end);
      ASSERT_EQ(x.path.size(), y.path.size()) << "curve " << s.curve.value();
      for (std::size_t i = 0; i < x.path.size(); ++i) EXPECT_TRUE(same_point(a.base(), x.path[i], y.path[i]));
    }
  }
  EXPECT_EQ(a.n_alive_patches(), n);
  EXPECT_EQ(a.n_alive_corners(), b.n_alive_corners());
  EXPECT_EQ(a.n_alive_curves(), b.n_alive_curves());
}

class UserCorners : public ::testing::TestWithParam<const char*> {};

TEST_P(UserCorners, a_corner_splits_the_patches_around_it_and_removing_it_gives_them_back) {
  const auto mesh = test::make_mesh(shapes::by_name(GetParam()));
  PatchLayout automatic = segment_layout(mesh).rough.layout;
  ASSERT_TRUE(automatic.user_corners.empty());
  // A point on the mesh: the centroid of a face in the middle of the face list.
  const Vec3 at = mesh->centroid(Face(mesh->n_faces() / 3));
  PatchLayout l = automatic;
  const UserCornerEdit added = add_user_corner(l, at);
  ASSERT_FALSE(added.whole) << added.why_whole;
  test::expect_valid_cover(l);
  // The new corner is at a vertex of the face, and the user corner is where it is.
  ASSERT_TRUE(added.corner.valid());
  EXPECT_LT(nearest_corner_distance(l, at), test::longest_edge(l.base()));
  ASSERT_EQ(l.user_corners.size(), 1u);
  EXPECT_EQ(l.user_corners[0], l.base().position(test::corner_vertex(l, added.corner)));
  EXPECT_EQ(user_corner_ids(l), std::vector<CornerId>{added.corner});
  // It takes at least the patch it lies in and makes a fan of triangles around itself, one per
  // corner on the region's boundary; the first patch's id is reused, nothing else changes.
  ASSERT_FALSE(added.replaced.empty());
  EXPECT_EQ(added.rebuilt.front(), added.replaced.front());
  EXPECT_GE(added.rebuilt.size(), 3u);
  for (PatchId p : added.rebuilt) EXPECT_TRUE(l.patch(p).is_triangle());
  EXPECT_EQ(l.n_alive_patches(), automatic.n_alive_patches() - added.replaced.size() + added.rebuilt.size());
  for (std::size_t p = 0; p < automatic.patches().size(); ++p)
    if (!std::binary_search(added.replaced.begin(), added.replaced.end(), PatchId(p))) {
      EXPECT_EQ(l.patches()[p].sides, automatic.patches()[p].sides) << "patch " << p;
    }
  // Removing it (the click a little off) merges the fan again: with one patch taken, that is the
  // patch as it was.
  const UserCornerEdit removed = remove_user_corner(l, at + Vec3(1e-4, 0, 0));
  ASSERT_FALSE(removed.whole) << removed.why_whole;
  EXPECT_EQ(removed.corner, added.corner);
  EXPECT_EQ(removed.replaced, added.rebuilt);
  EXPECT_TRUE(l.user_corners.empty());
  test::expect_valid_cover(l);
  if (added.replaced.size() == 1) expect_same_live(l, automatic);
}

INSTANTIATE_TEST_SUITE_P(Shapes, UserCorners, ::testing::Values("icosphere", "plane"));

TEST(UserCornersLocal, removing_a_corner_with_many_neighbours_leaves_quads) {
  // Two corners in one patch's region, the second inside the first's fan: removing the first
  // merges its fan (with the second's triangles in it) into a region of five or more corners,
  // which is split into quads and at most one triangle.
  const auto mesh = test::make_mesh(shapes::icosphere(4));
  PatchLayout l = segment_layout(mesh).rough.layout;
  const Vec3 a = mesh->centroid(Face(100));
  const UserCornerEdit first = add_user_corner(l, a);
  ASSERT_FALSE(first.whole) << first.why_whole;
  // A point in a fan triangle: the middle of a spoke's path, moved a little into a triangle.
  const Curve& spoke = [&]() -> const Curve& {
    for (const Curve& k : l.curves())
      if (k.alive && k.start == first.corner) return k;
    throw std::logic_error("no spoke");
  }();
  const Vec3 b = spoke.path[spoke.path.size() / 2].position(*mesh);
  const UserCornerEdit second = add_user_corner(l, b);
  ASSERT_FALSE(second.whole) << second.why_whole;
  test::expect_valid_cover(l);
  const PatchLayout before = l;
  const UserCornerEdit removed = remove_user_corner(l, l.user_corners[0]);
  ASSERT_FALSE(removed.whole) << removed.why_whole;
  test::expect_valid_cover(l);
  EXPECT_EQ(removed.corner, first.corner);
  std::size_t triangles = 0;
  for (PatchId p : removed.rebuilt) triangles += l.patch(p).is_triangle();
  EXPECT_LE(triangles, 1u);
  EXPECT_EQ(user_corner_ids(l), std::vector<CornerId>{second.corner});
}

TEST(UserCornersLocal, a_corner_moved_away_from_its_point_is_removed_by_segmenting_again) {
  const auto mesh = test::make_mesh(shapes::icosphere(5));
  PatchLayout l = segment_layout(mesh).rough.layout;
  const UserCornerEdit added = add_user_corner(l, mesh->centroid(Face(10)));
  ASSERT_FALSE(added.whole);
  const Vec3 point = l.user_corners[0];
  // Moved a third of the way to a neighbouring corner: no longer within reach of its point.
  CornerId other;
  for (const Curve& k : l.curves())
    if (k.alive && k.start == added.corner) other = k.end;
  const Vec3 to = (2 * point + l.corner(other).point.position(*mesh)) / 3;
  move_corner(l, added.corner, to.normalized());
  ASSERT_FALSE(user_corner_ids(l)[0].valid());
  SegmentedLayout segmentation;
  const UserCornerEdit removed = remove_user_corner(l, point, {}, &segmentation);
  EXPECT_TRUE(removed.whole);
  EXPECT_NE(removed.why_whole.find("no longer a corner of the layout"), std::string::npos) << removed.why_whole;
  EXPECT_TRUE(l.user_corners.empty());
  EXPECT_GT(segmentation.tiled.tiles.n_tiles(), 0u);
  test::expect_valid_cover(l);
}

TEST(UserCornersErrors, bad_points_leave_the_layout_as_it_was) {
  const auto mesh = test::make_mesh(shapes::icosphere(2));
  PatchLayout l = segment_layout(mesh).rough.layout;
  const PatchLayout before = l;
  EXPECT_THROW(add_user_corner(l, Vec3(3, 0, 0)), InvalidInputError);  // off the mesh
  EXPECT_THROW(remove_user_corner(l, Vec3(1, 0, 0)), InvalidInputError);  // there are none
  test::expect_same_layout(l, before);
  add_user_corner(l, mesh->centroid(Face(0)));
  const PatchLayout one = l;
  try {
    remove_user_corner(l, -mesh->centroid(Face(0)));
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("no user corner near"), std::string::npos) << e.what();
  }
  // Two corners on one face.
  EXPECT_THROW(add_user_corner(l, 0.999 * mesh->centroid(Face(0)) + 0.001 * mesh->position(mesh->vertex(Face(0), 0))),
               InvalidInputError);
  test::expect_same_layout(l, one);
}

}  // namespace
}  // namespace meshfit

#include "meshfit/layout/layout_json.h"

namespace meshfit {
namespace {

TEST(UserCornersJson, are_saved_and_loaded_with_the_layout) {
  const auto mesh = test::make_mesh(shapes::icosphere(2));
  PatchLayout l = segment_layout(mesh).rough.layout;
  add_user_corner(l, mesh->centroid(Face(7)));
  const PatchLayout loaded = layout_from_json(layout_to_json(l), mesh, "mem");
  test::expect_same_layout(l, loaded);
  EXPECT_EQ(loaded.user_corners, l.user_corners);
  nlohmann::json j = layout_to_json(l);
  j["user_corners"][0] = {1, "x", 2};
  try {
    layout_from_json(j, mesh, "L.json");
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("L.json: user_corners[0][1]: expected a number"), std::string::npos) << e.what();
  }
  // A layout without user corners has no key (older readers see the same document as before).
  EXPECT_FALSE(layout_to_json(segment_layout(mesh).rough.layout).contains("user_corners"));
}

}  // namespace
}  // namespace meshfit
