#pragma once
// Checks on a quadrangulated layout shared by the quadrangulate tests.

#include <gtest/gtest.h>

#include "layout/layout_test_util.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/layout/quadrangulate.h"

namespace meshfit::test {

//! quadrangulate(layout) gives quads only, a valid layout covering the mesh, and a consistent report.
inline QuadrangulateReport expect_quadrangulated(PatchLayout& layout, const QuadrangulateOptions& options = {}) {
  const std::size_t patches_before = layout.n_alive_patches();
  const long chi = static_cast<long>(layout.n_alive_corners()) - static_cast<long>(layout.n_alive_curves()) +
                   static_cast<long>(layout.n_alive_patches());
  const QuadrangulateReport r = quadrangulate(layout, options);
  for (const Patch& p : layout.patches())
    if (p.alive) {
      EXPECT_TRUE(p.is_quad()) << p.sides.size() << " sides";
    }
  expect_valid_cover(layout);
  EXPECT_EQ(r.quads_after, layout.n_alive_patches());
  EXPECT_EQ(r.triangles_before + r.quads_before, patches_before);
  // Each step's patch count: a merge -1, a walk (two triangles and the quads between) -1, a split
  // triangle +2, a crossed quad +1, a doubly crossed one +3, two quads merged at a doublet -1.
  EXPECT_EQ(r.triangles_walked % 2, 0u);
  EXPECT_LE(r.triangles_walked / 2, r.quads_walked);
  // (A walk to the boundary keeps the count: the triangle becomes a quad.)
  EXPECT_EQ(patches_before - r.pairs_merged - r.triangles_walked / 2 + 2 * r.triangles_split + r.quads_split_two + 3 * r.quads_split_four -
                r.doublets_merged,
            r.quads_after);
  EXPECT_EQ(r.triangles_before, 2 * r.pairs_merged + r.triangles_walked + r.triangles_to_boundary + r.triangles_split);
  // The Euler characteristic is kept.
  EXPECT_EQ(static_cast<long>(layout.n_alive_corners()) - static_cast<long>(layout.n_alive_curves()) +
                static_cast<long>(layout.n_alive_patches()),
            chi);
  // The result round-trips through its file (corners inside edges included) and is a fixed point.
  const nlohmann::json j = layout_to_json(layout);
  const PatchLayout loaded = layout_from_json(j, layout.base_ptr(), "quadrangulated");
  expect_same_layout(layout, loaded);
  PatchLayout again = layout;
  const QuadrangulateReport twice = quadrangulate(again, options);
  EXPECT_EQ(twice.pairs_merged + twice.triangles_walked + twice.triangles_to_boundary + twice.triangles_split + twice.quads_split_two + twice.quads_split_four, 0u);
  expect_same_layout(layout, again);
  if (r.quads_after > 0) {
    EXPECT_GT(r.after.angle_min, 0.0);
    EXPECT_LE(r.after.angle_min, r.after.angle_median);
    EXPECT_LE(r.after.angle_median, r.after.angle_max);
    EXPECT_LE(r.after.angle_max, 180.0);
    EXPECT_GE(r.after.ratio_median, 1.0);
    EXPECT_LE(r.after.ratio_median, r.after.ratio_max);
  }
  return r;
}

}  // namespace meshfit::test
