// Adding and removing user corners on segmented dev-corpus meshes, on the segmentation's layout and
// on its quadrangulation (a layout with earlier edits): the edit is local where it can be (the
// patches outside the region it names, their curves and every other corner are kept exactly), the
// result is valid, and most edits are local.

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "edit_test_util.h"
#include "meshfit/layout/edit_user_corners.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/load_mesh.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

//! Every live patch of `before` outside `region` is in `after` with the same sides, their curves
//! with the same corners and paths; every corner of `before` but `removed` is alive at the same point.
void expect_kept_outside(const PatchLayout& before, const PatchLayout& after, const std::vector<PatchId>& region, CornerId removed) {
  std::size_t kept = 0;
  for (std::size_t p = 0; p < before.patches().size(); ++p) {
    const Patch& b = before.patches()[p];
    if (!b.alive || std::binary_search(region.begin(), region.end(), PatchId(p))) continue;
    ASSERT_LT(p, after.patches().size());
    const Patch& a = after.patches()[p];
    ASSERT_TRUE(a.alive) << "patch " << p;
    ASSERT_EQ(a.sides, b.sides) << "patch " << p;
    for (const PatchSide& s : b.sides) {
      const Curve &cb = before.curve(s.curve), &ca = after.curve(s.curve);
      ASSERT_TRUE(ca.alive);
      EXPECT_EQ(ca.start, cb.start);
      EXPECT_EQ(ca.end, cb.end);
      ASSERT_EQ(ca.path.size(), cb.path.size()) << "curve " << s.curve.value();
      for (std::size_t i = 0; i < ca.path.size(); ++i) EXPECT_TRUE(same_point(before.base(), ca.path[i], cb.path[i]));
    }
    ++kept;
  }
  EXPECT_GT(kept, 0u);
  for (std::size_t c = 0; c < before.corners().size(); ++c) {
    if (!before.corners()[c].alive || CornerId(c) == removed) continue;
    ASSERT_TRUE(after.corners()[c].alive) << "corner " << c;
    EXPECT_TRUE(same_point(before.base(), after.corners()[c].point, before.corners()[c].point)) << "corner " << c;
  }
}

struct Tally {
  int added_locally = 0, added = 0, removed_locally = 0, removed = 0;
  std::vector<std::string> whole;
};

void try_corners(const PatchLayout& start, Tally& tally) {
  const SurfaceMesh& m = start.base();
  constexpr int n_points = 10;
  for (int i = 0; i < n_points; ++i) {
    const Face f(static_cast<std::size_t>((2 * i + 1) * m.n_faces() / (2 * n_points)));
    const Vec3 at = m.centroid(f);
    SCOPED_TRACE("point " + std::to_string(i) + " on face " + std::to_string(f.value()));
    PatchLayout l = start;
    UserCornerEdit r;
    try {
      r = add_user_corner(l, at);
    } catch (const InvalidInputError&) {
      continue;  // a face whose vertices are all corners
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    ++tally.added;
    test::expect_valid_cover(l);
    ASSERT_EQ(l.user_corners.size(), start.user_corners.size() + 1);
    if (r.whole) {
      tally.whole.push_back(r.why_whole);
      continue;
    }
    ++tally.added_locally;
    expect_kept_outside(start, l, r.replaced, CornerId());
    ASSERT_TRUE(r.corner.valid());
    EXPECT_LE((l.corner(r.corner).point.position(m) - at).norm(), test::longest_edge(m));
    EXPECT_EQ(user_corner_ids(l).back(), r.corner);
    // And away again: the fan around it is the region, the rest is as it was before the corner.
    const PatchLayout added = l;
    const UserCornerEdit back = remove_user_corner(l, at);
    ++tally.removed;
    test::expect_valid_cover(l);
    EXPECT_EQ(l.user_corners, start.user_corners);
    if (back.whole) {
      tally.whole.push_back(back.why_whole);
      continue;
    }
    ++tally.removed_locally;
    EXPECT_EQ(back.corner, r.corner);
    EXPECT_EQ(back.replaced, r.rebuilt);
    expect_kept_outside(added, l, back.replaced, r.corner);
    expect_kept_outside(start, l, r.replaced, CornerId());
  }
}

class UserCornersCorpus : public testing::TestWithParam<std::string> {};

TEST_P(UserCornersCorpus, adding_and_removing_corners_keeps_the_layout_outside_their_patches) {
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(GetParam()).string()).build.mesh);
  const PatchLayout rough = segment_layout(mesh).rough.layout;
  PatchLayout quads = rough;
  quadrangulate(quads);
  for (const PatchLayout* start : std::vector<const PatchLayout*>{&rough, &quads}) {
    SCOPED_TRACE(start == &rough ? "rough layout" : "quadrangulated");
    Tally t;
    try_corners(*start, t);
    std::cout << GetParam() << (start == &rough ? " rough" : " quads") << ": added " << t.added_locally << "/" << t.added << " locally, removed "
              << t.removed_locally << "/" << t.removed << " locally\n";
    for (const std::string& w : t.whole) std::cout << "  whole: " << w << "\n";
    // Most additions are local (on the dev corpus all but one layout's one point, a closed layout
    // of two quads), and every removal of a corner added locally is.
    EXPECT_GE(10 * t.added_locally, 9 * t.added);
    EXPECT_EQ(t.removed_locally, t.removed);
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, UserCornersCorpus, testing::ValuesIn(test::dev_corpus()), test::CorpusTestName{});

}  // namespace
}  // namespace meshfit
