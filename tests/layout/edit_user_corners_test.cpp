#include "meshfit/layout/edit_user_corners.h"

#include <gtest/gtest.h>

#include "edit_test_util.h"

namespace meshfit {
namespace {

// The layout corner nearest to p, and its distance.
double nearest_corner_distance(const PatchLayout& l, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < l.corners().size(); ++c)
    if (l.corners()[c].alive) best = std::min(best, (l.base().position(test::corner_vertex(l, CornerId(c))) - p).norm());
  return best;
}

class UserCorners : public ::testing::TestWithParam<const char*> {};

TEST_P(UserCorners, add_then_remove_gives_the_automatic_layout_back) {
  const auto mesh = test::make_mesh(shapes::by_name(GetParam()));
  PatchLayout automatic = segment_layout(mesh).rough.layout;
  ASSERT_TRUE(automatic.user_corners.empty());
  // A point on the mesh: the centroid of a face in the middle of the face list.
  const Vec3 at = mesh->centroid(Face(mesh->n_faces() / 3));
  PatchLayout l = automatic;
  add_user_corner(l, at);
  ASSERT_EQ(l.user_corners.size(), 1u);
  EXPECT_LT((l.user_corners[0] - at).norm(), 1e-12);
  test::expect_valid_cover(l);
  // The user corner's tile's site is its face, moved to a vertex: a corner within an edge of it.
  EXPECT_LT(nearest_corner_distance(l, at), test::longest_edge(l.base()));
  // Removing it again segments as if it had never been there (segmentation is deterministic).
  remove_user_corner(l, at + Vec3(1e-4, 0, 0));
  EXPECT_TRUE(l.user_corners.empty());
  if (l.base_ptr() == automatic.base_ptr()) test::expect_same_layout(l, automatic);
  test::expect_valid_cover(l);
}

INSTANTIATE_TEST_SUITE_P(Shapes, UserCorners, ::testing::Values("icosphere", "plane"));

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
