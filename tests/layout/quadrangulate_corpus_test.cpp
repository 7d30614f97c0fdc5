// quadrangulate on the automatic layout of every dev-corpus mesh.

#include "meshfit/layout/quadrangulate.h"

#include <gtest/gtest.h>

#include "layout/quad_check.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/pipeline/fit_job.h"
#include "support/test_support.h"

namespace meshfit {

TEST(QuadrangulateCorpus, every_dev_mesh_gets_an_all_quad_layout) {
  for (const std::string& name : test::dev_corpus()) {
    SCOPED_TRACE(name);
    const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(name).string()).build.mesh);
    PatchLayout layout = segment_layout(mesh).rough.layout;
    const QuadrangulateReport r = test::expect_quadrangulated(layout);
    std::cout << name << ": " << r.triangles_before << " triangles, " << r.quads_before << " quads -> " << r.pairs_merged
              << " pairs, " << r.triangles_walked << " walked through " << r.quads_walked << " quads, " << r.triangles_split << " split, " << r.quads_after << " quads; angles " << r.after.angle_min << ".."
              << r.after.angle_max << " (median " << r.after.angle_median << "), side ratio median " << r.after.ratio_median
              << " max " << r.after.ratio_max << "\n";
  }
}

// Pairing every triangle leaves corners inside two patches (doublets, where the fits fold) on most
// dev meshes; the default pairing keeps every corner in three patches where that costs no split,
// and has no more doublets than the plain one on any of them, and none on some that had them.
TEST(QuadrangulateCorpus, the_default_pairing_leaves_fewer_corners_inside_two_patches) {
  std::size_t plain_total = 0, kept_total = 0, removed_everywhere = 0;
  for (const std::string& name : test::dev_corpus()) {
    SCOPED_TRACE(name);
    const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(name).string()).build.mesh);
    const PatchLayout rough = segment_layout(mesh).rough.layout;
    PatchLayout kept = rough, plain = rough;
    QuadrangulateOptions off;
    off.keep_corners_in_three = false;
    const QuadrangulateReport k = test::expect_quadrangulated(kept), p = test::expect_quadrangulated(plain, off);
    EXPECT_FALSE(p.corners_kept_in_three);
    EXPECT_EQ(p.doublets_merged, 0u);
    EXPECT_EQ(k.doublet_corners, doublet_corners(kept));
    EXPECT_LE(k.doublet_corners, p.doublet_corners);
    // The pairing that keeps corners in three is kept where it splits no more triangles, or where
    // its extra patches are few for the doublets it avoids (QuadrangulateOptions::keep_corners_in_three).
    if (k.corners_kept_in_three && k.triangles_split > p.triangles_split) {
      EXPECT_LT(k.doublet_corners, p.doublet_corners);
      EXPECT_LE(k.quads_after, p.quads_after + QuadrangulateOptions::patches_per_doublet * (p.doublet_corners - k.doublet_corners));
    }
    plain_total += p.doublet_corners;
    kept_total += k.doublet_corners;
    removed_everywhere += p.doublet_corners > 0 && k.doublet_corners == 0;
  }
  EXPECT_LT(kept_total, plain_total);
  EXPECT_GE(removed_everywhere, 2u);
}

TEST(QuadrangulateCorpus, four_triangles_around_a_closed_surface_are_split_not_paired_into_a_pillow) {
  // Given a coarse sphere (320 faces) that `meshfit fit` lays out by four tiles (four triangles, every
  // corner in three of them),
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh("geosphere.off").string()).build.mesh);
  const PatchLayout rough = segment_layout(mesh, SegmentationSettings{}.options()).rough.layout;
  std::size_t triangles = 0;
  for (const Patch& p : rough.patches()) triangles += p.alive && p.is_triangle();
  ASSERT_EQ(triangles, 4u);
  ASSERT_EQ(rough.patches().size(), 4u);
  // paired as many as possible they would be two quads whose four corners are each inside both (doublets,
  // where the fit folds);
  PatchLayout plain = rough;
  QuadrangulateOptions off;
  off.keep_corners_in_three = false;
  const QuadrangulateReport p = test::expect_quadrangulated(plain, off);
  EXPECT_EQ(p.quads_after, 2u);
  EXPECT_EQ(p.doublet_corners, 4u);
  // by default each is split into three quads: twelve, with no doublet.
  PatchLayout kept = rough;
  const QuadrangulateReport k = test::expect_quadrangulated(kept);
  EXPECT_TRUE(k.corners_kept_in_three);
  EXPECT_EQ(k.triangles_split, 4u);
  EXPECT_EQ(k.quads_after, 12u);
  EXPECT_EQ(k.doublet_corners, 0u);
  EXPECT_EQ(doublet_corners(kept), 0u);
}

}  // namespace meshfit
