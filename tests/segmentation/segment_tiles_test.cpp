// segment_tiles: grow_tiles, refining the mesh where the tiles run out of faces.

#include "meshfit/segmentation/segment_tiles.h"

#include <algorithm>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/mesh_info.h"
#include "meshfit/mesh/refine.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/segmentation/corners.h"
#include "meshfit/segmentation/validate_tiles.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

std::shared_ptr<const SurfaceMesh> mesh_of(const PolygonSoup& soup) {
  return std::make_shared<const SurfaceMesh>(build_mesh_or_throw(soup).mesh);
}

double area(const SurfaceMesh& m) {
  double a = 0;
  for (std::size_t f = 0; f < m.n_faces(); ++f) a += m.face_area(Face(f));
  return a;
}

// The result partitions its own mesh validly and that mesh is a refinement of the input.
void expect_valid_refinement(const SurfaceMesh& input, const TiledMesh& r) {
  const TileValidation v = validate_tiles(*r.mesh, r.tiles);
  EXPECT_TRUE(v.valid()) << v.summary();
  ASSERT_EQ(r.face_origin.size(), r.mesh->n_faces());
  for (const Face f : r.face_origin) ASSERT_LT(f.index(), input.n_faces());
  for (std::size_t v0 = 0; v0 < input.n_vertices(); ++v0) EXPECT_EQ(r.mesh->position(Vertex(v0)), input.position(Vertex(v0)));
  EXPECT_NEAR(area(*r.mesh), area(input), 1e-12 * area(input));
  const MeshInfo a = compute_mesh_info(input), b = compute_mesh_info(*r.mesh);
  ASSERT_EQ(a.components.size(), b.components.size());
  for (std::size_t c = 0; c < a.components.size(); ++c) EXPECT_EQ(a.components[c].genus, b.components[c].genus);
  EXPECT_EQ(static_cast<std::size_t>(r.refinements), r.refined_because.size());
  EXPECT_LE(r.refined_faces, input.n_faces());
}

TEST(SegmentTiles, no_refinement_when_growth_converges) {
  // Given a mesh grow_tiles handles, the driver partitions the input itself, as grow_tiles does.
  const auto mesh = mesh_of(shapes::torus(48, 16));
  const TiledMesh r = segment_tiles(mesh);
  EXPECT_EQ(r.mesh, mesh);
  EXPECT_EQ(r.refinements, 0);
  EXPECT_EQ(r.refined_faces, 0u);
  for (std::size_t f = 0; f < mesh->n_faces(); ++f) EXPECT_EQ(r.face_origin[f], Face(f));
  const TilePartition direct = grow_tiles(*mesh);
  EXPECT_EQ(r.tiles.tile_of_face, direct.tile_of_face);
  expect_valid_refinement(*mesh, r);
}

TEST(SegmentTiles, tiny_handles_converge_through_refinement) {
  // Given handles only a few faces thick (grow_tiles alone fails on each), the driver refines
  // near the failing places and converges to valid tiles on a refinement of the same surface.
  for (const PolygonSoup& soup : {shapes::torus(40, 3), shapes::holed_plate(1, 1), shapes::holed_plate(2, 1)}) {
    SCOPED_TRACE(soup.source);
    const auto mesh = mesh_of(soup);
    EXPECT_THROW(grow_tiles(*mesh), TileGrowthError);
    const TiledMesh r = segment_tiles(mesh);
    EXPECT_GE(r.refinements, 1);
    EXPECT_GT(r.refined_faces, 0u);
    EXPECT_GT(r.mesh->n_faces(), mesh->n_faces());
    expect_valid_refinement(*mesh, r);
  }
}

TEST(SegmentTiles, without_refinement_a_tiny_handle_fails_clearly) {
  const auto mesh = mesh_of(shapes::holed_plate(1, 1));
  SegmentTilesOptions o;
  o.max_refinements = 0;
  try {
    segment_tiles(mesh, o);
    FAIL() << "expected a TileGrowthError";
  } catch (const TileGrowthError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.bound(), GrowthBound::no_free_face);
    EXPECT_NE(what.find("did not converge"), std::string::npos) << what;
    EXPECT_NE(what.find("more_than_four"), std::string::npos) << what;
    EXPECT_NE(what.find(" at vertex "), std::string::npos) << what;
  }
}

TEST(SegmentTiles, too_few_passes_say_how_many_were_done) {
  // Given a handle that needs k passes, allowing k - 1 fails and the message counts them.
  const auto mesh = mesh_of(shapes::torus(40, 3));
  const TiledMesh full = segment_tiles(mesh);
  ASSERT_GE(full.refinements, 1);
  SegmentTilesOptions o;
  o.max_refinements = full.refinements - 1;
  try {
    segment_tiles(mesh, o);
    FAIL() << "expected a TileGrowthError";
  } catch (const TileGrowthError& e) {
    const std::string what = e.what();
    if (o.max_refinements > 0) {
      EXPECT_NE(what.find("after " + std::to_string(o.max_refinements) + " refinement passes"), std::string::npos) << what;
    }
  }
}

TEST(SegmentTiles, the_paper_disk_tests_corner_bound_is_not_refined) {
  // Given the paper's literal disk test, which needs more corners than a closed mesh's faces allow at
  // any resolution, when growth stops at the corner bound, then segment_tiles fails at once on the
  // input (no refinement pass: each would only enlarge the mesh and the corners it needs).
  const auto mesh = mesh_of(shapes::torus(48, 16));
  SegmentTilesOptions o;
  o.tiles.disk_test = DiskTest::paper;
  try {
    segment_tiles(mesh, o);
    FAIL() << "expected a TileGrowthError";
  } catch (const TileGrowthError& e) {
    EXPECT_EQ(e.bound(), GrowthBound::corners) << e.what();
    EXPECT_EQ(std::string(e.what()).find("refinement passes"), std::string::npos) << e.what();
  }
}

TEST(SegmentTiles, user_corner_points_are_snapped_on_the_refined_mesh) {
  // Given corner points at two face centroids of a mesh that needs refinement,
  const auto mesh = mesh_of(shapes::holed_plate(2, 1));
  SegmentTilesOptions o;
  for (const std::size_t f : {std::size_t{3}, mesh->n_faces() / 2})
    o.corners.push_back({mesh->centroid(Face(f)), "face " + std::to_string(f)});
  // when the driver refines,
  const TiledMesh r = segment_tiles(mesh, o);
  ASSERT_GE(r.refinements, 1);
  expect_valid_refinement(*mesh, r);
  // then the first tiles are the user's, each on a face of the refined mesh holding its point.
  ASSERT_GE(r.tiles.n_tiles(), o.corners.size());
  for (std::size_t i = 0; i < o.corners.size(); ++i) {
    const Corner& c = r.tiles.corners[i];
    EXPECT_EQ(c.reason, CornerReason::user);
    const auto vs = r.mesh->vertices(c.face);
    const Vec3 q = closest_point_on_triangle(o.corners[i].position, r.mesh->position(vs[0]), r.mesh->position(vs[1]),
                                             r.mesh->position(vs[2]));
    EXPECT_LT((q - o.corners[i].position).norm(), 1e-12);
  }
}

TEST(SegmentTiles, corner_faces_in_the_tile_options_are_refused) {
  const auto mesh = mesh_of(shapes::icosphere(2));
  SegmentTilesOptions o;
  o.tiles.corner_faces = {Face(0)};
  EXPECT_THROW(segment_tiles(mesh, o), InvalidInputError);
}

TEST(SegmentTiles, progress_is_monotone_and_ends_at_one_without_size_corners_too) {
  const auto mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(shapes::torus(40, 3)).mesh);
  std::vector<double> fractions;
  SegmentTilesOptions options;
  options.progress = [&fractions](double f) { fractions.push_back(f); };
  const TiledMesh tiled = segment_tiles(mesh, options);
  EXPECT_GT(tiled.refinements, 0);  // the case of a growth started again
  test::expect_progress(fractions);
  options.progress = {};
  EXPECT_EQ(segment_tiles(mesh, options).tiles.tile_of_face, tiled.tiles.tile_of_face);
}

TEST(SegmentTiles, a_partition_carried_onto_a_refinement_keeps_its_tiles) {
  // Given the tiles of an open cylinder (two boundary loops, sites on the boundary among them),
  const auto mesh = mesh_of(shapes::open_cylinder(24, 8));
  const TiledMesh tiled = segment_tiles(mesh);
  ASSERT_EQ(tiled.mesh, mesh);
  // when every face with a boundary edge and a few inner ones are split at their midpoints,
  std::vector<char> marked(mesh->n_faces(), 0);
  for (std::size_t h = 0; h < mesh->n_halfedges(); ++h)
    if (mesh->is_boundary(Halfedge(h))) marked[h / 3] = 1;
  for (std::size_t f = 0; f < mesh->n_faces(); f += 17) marked[f] = 1;
  const RefineResult refined = refine_faces(*mesh, marked);
  ASSERT_GT(refined.red_faces, 0u);
  const TilePartition carried = partition_on_refined(tiled.tiles, *mesh, refined.mesh, refined.face_origin);
  // then each face is in its parent's tile, each site lies in the old site (on the boundary where that
  // was), the corners keep their reasons and vertices, and the partition is valid on the finer mesh.
  ASSERT_EQ(carried.tile_of_face.size(), refined.mesh.n_faces());
  for (std::size_t f = 0; f < refined.mesh.n_faces(); ++f)
    EXPECT_EQ(carried.tile_of_face[f], tiled.tiles.tile_of_face[refined.face_origin[f].index()]);
  ASSERT_EQ(carried.n_tiles(), tiled.tiles.n_tiles());
  std::size_t boundary_sites = 0;
  for (std::size_t t = 0; t < carried.n_tiles(); ++t) {
    const Face old_site = tiled.tiles.corners[t].face, site = carried.corners[t].face;
    EXPECT_EQ(refined.face_origin[site.index()], old_site);
    EXPECT_EQ(carried.corners[t].reason, tiled.tiles.corners[t].reason);
    EXPECT_EQ(carried.corners[t].vertex, tiled.tiles.corners[t].vertex);
    const auto on_boundary = [](const SurfaceMesh& m, Face f) {
      const auto vs = m.vertices(f);
      return std::any_of(vs.begin(), vs.end(), [&](Vertex v) { return m.is_boundary(v); });
    };
    if (on_boundary(*mesh, old_site)) {
      ++boundary_sites;
      EXPECT_TRUE(on_boundary(refined.mesh, site)) << "tile " << t;
    }
  }
  EXPECT_GT(boundary_sites, 0u);
  const TileValidation v = validate_tiles(refined.mesh, carried);
  EXPECT_TRUE(v.valid()) << v.summary();
  // Sizes that do not belong together are refused.
  EXPECT_THROW(partition_on_refined(tiled.tiles, refined.mesh, refined.mesh, refined.face_origin), InternalError);
}

TEST(SegmentTiles, deterministic) {
  const auto mesh = mesh_of(shapes::holed_plate(3, 1));
  const TiledMesh a = segment_tiles(mesh), b = segment_tiles(mesh);
  EXPECT_EQ(a.refinements, b.refinements);
  EXPECT_EQ(a.face_origin, b.face_origin);
  EXPECT_EQ(a.tiles.tile_of_face, b.tiles.tile_of_face);
  ASSERT_EQ(a.mesh->n_vertices(), b.mesh->n_vertices());
  EXPECT_TRUE(std::equal(a.mesh->triangles().begin(), a.mesh->triangles().end(), b.mesh->triangles().begin()));
}

}  // namespace
}  // namespace meshfit
