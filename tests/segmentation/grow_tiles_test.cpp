// Tile growth on shapes with known topology: every result must pass validate_tiles.

#include "meshfit/segmentation/grow_tiles.h"

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/mesh/topology.h"
#include "meshfit/segmentation/validate_tiles.h"

namespace meshfit {
namespace {

SurfaceMesh mesh_of(const PolygonSoup& soup) { return build_mesh_or_throw(soup).mesh; }

std::size_t count_reason(const TilePartition& p, CornerReason r) {
  std::size_t n = 0;
  for (const auto& c : p.corners) n += c.reason == r;
  return n;
}

void expect_valid(const SurfaceMesh& mesh, const TilePartition& p) {
  const TileValidation v = validate_tiles(mesh, p);
  EXPECT_TRUE(v.valid()) << v.summary();
  ASSERT_EQ(p.tile_of_face.size(), mesh.n_faces());
  for (std::size_t t = 0; t < p.n_tiles(); ++t) EXPECT_EQ(p.tile_of_face[p.site(TileId(t)).index()], TileId(t));
}

TEST(GrowTiles, icosphere_is_cut_into_valid_disks) {
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(3));
  const TilePartition p = grow_tiles(mesh);
  expect_valid(mesh, p);
  // One seed on one component; a closed surface needs at least 4 tiles (a tetrahedron's dual).
  EXPECT_EQ(count_reason(p, CornerReason::seed), 1u);
  EXPECT_GE(p.n_tiles(), 4u);
}

TEST(GrowTiles, torus_handle_is_broken) {
  const SurfaceMesh mesh = mesh_of(shapes::torus(48, 16));
  const TilePartition p = grow_tiles(mesh);
  expect_valid(mesh, p);
  // Growth from one seed wraps around the handle: corners were added for that.
  EXPECT_GT(count_reason(p, CornerReason::non_disk) + count_reason(p, CornerReason::shared_boundary) +
                count_reason(p, CornerReason::closed_chain),
            0u);
}

TEST(GrowTiles, genus_two_surface) {
  const SurfaceMesh mesh = mesh_of(shapes::holed_plate(2, 8));
  expect_valid(mesh, grow_tiles(mesh));
}

TEST(GrowTiles, open_disk_tiles_meet_the_boundary_in_one_arc) {
  for (const auto& soup : {shapes::plane_grid(30, 30), shapes::height_field(40, 25, [](double x, double y) { return 0.2 * x * y; })}) {
    const SurfaceMesh mesh = mesh_of(soup);
    const TilePartition p = grow_tiles(mesh);
    expect_valid(mesh, p);
    EXPECT_GE(p.n_tiles(), 3u);
  }
}

TEST(GrowTiles, open_cylinder) {
  const SurfaceMesh mesh = mesh_of(shapes::open_cylinder(40, 20));
  expect_valid(mesh, grow_tiles(mesh));
}

TEST(GrowTiles, every_component_is_partitioned_on_its_own) {
  const SurfaceMesh mesh = mesh_of(shapes::disjoint_union({shapes::icosphere(2), shapes::torus(32, 12), shapes::plane_grid(12, 12)}));
  const TilePartition p = grow_tiles(mesh);
  expect_valid(mesh, p);
  const FaceComponents comps = face_components(mesh);
  ASSERT_EQ(comps.count, 3u);
  EXPECT_EQ(count_reason(p, CornerReason::seed), 3u);
  // No tile spans two components, and each component has its own tiles.
  std::vector<int> comp_of_tile(p.n_tiles(), -1);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    int& c = comp_of_tile[p.tile_of_face[f].index()];
    if (c < 0) c = comps.component[f];
    EXPECT_EQ(c, comps.component[f]);
  }
}

TEST(GrowTiles, user_corners_are_the_first_sites) {
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(3));
  TileOptions o;
  o.corner_faces = {Face(0), Face(100), Face(500), Face(900), Face(1200)};
  const TilePartition p = grow_tiles(mesh, o);
  expect_valid(mesh, p);
  for (std::size_t i = 0; i < o.corner_faces.size(); ++i) {
    EXPECT_EQ(p.corners[i].face, o.corner_faces[i]);
    EXPECT_EQ(p.corners[i].reason, CornerReason::user);
  }
  EXPECT_EQ(count_reason(p, CornerReason::seed), 0u);
}

TEST(GrowTiles, user_corners_on_one_component_seed_the_others) {
  const SurfaceMesh mesh = mesh_of(shapes::disjoint_union({shapes::icosphere(2), shapes::icosphere(2)}));
  TileOptions o;
  o.corner_faces = {Face(3)};
  const TilePartition p = grow_tiles(mesh, o);
  expect_valid(mesh, p);
  EXPECT_EQ(count_reason(p, CornerReason::user), 1u);
  EXPECT_EQ(count_reason(p, CornerReason::seed), 1u);
}

TEST(GrowTiles, bad_corner_faces_are_input_errors) {
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(1));
  TileOptions o;
  o.corner_faces = {Face(1), Face(1)};
  EXPECT_THROW(grow_tiles(mesh, o), InvalidInputError);
  o.corner_faces = {Face(static_cast<std::int32_t>(mesh.n_faces()))};
  EXPECT_THROW(grow_tiles(mesh, o), InvalidInputError);
}

TEST(GrowTiles, same_seed_gives_the_same_partition) {
  const SurfaceMesh mesh = mesh_of(shapes::torus(40, 14));
  TileOptions o;
  o.seed = 7;
  const TilePartition a = grow_tiles(mesh, o), b = grow_tiles(mesh, o);
  EXPECT_EQ(a.tile_of_face, b.tile_of_face);
  ASSERT_EQ(a.corners.size(), b.corners.size());
  for (std::size_t i = 0; i < a.corners.size(); ++i) {
    EXPECT_EQ(a.corners[i].face, b.corners[i].face);
    EXPECT_EQ(a.corners[i].reason, b.corners[i].reason);
  }
}

TEST(GrowTiles, different_seeds_are_still_valid) {
  const SurfaceMesh mesh = mesh_of(shapes::torus(40, 14));
  std::vector<Face> first_sites;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    TileOptions o;
    o.seed = seed;
    const TilePartition p = grow_tiles(mesh, o);
    expect_valid(mesh, p);
    first_sites.push_back(p.corners[0].face);
  }
  std::sort(first_sites.begin(), first_sites.end());
  EXPECT_GT(std::unique(first_sites.begin(), first_sites.end()) - first_sites.begin(), 1);
}

TEST(GrowTiles, paper_disk_test_adds_more_corners_than_the_exact_one) {
  // Given a grid where growth fills notches (faces joining the tile across two edges): at 5x5 the
  // literal test meets such faces and still converges (from 7x7 on it runs out of corners; at 3x3
  // it never meets one)
  const SurfaceMesh mesh = mesh_of(shapes::plane_grid(5, 5));
  TileOptions exact, paper;
  paper.disk_test = DiskTest::paper;
  // When both tests grow tiles from the same seed
  const TilePartition a = grow_tiles(mesh, exact);
  const TilePartition b = grow_tiles(mesh, paper);
  // Then both are valid, and the paper's test added non-disk corners the exact one did not need
  expect_valid(mesh, a);
  expect_valid(mesh, b);
  EXPECT_GT(count_reason(b, CornerReason::non_disk), count_reason(a, CornerReason::non_disk));
  EXPECT_GT(b.n_tiles(), a.n_tiles());
}

TEST(GrowTiles, bounds_stop_with_a_topology_error_naming_the_condition) {
  const SurfaceMesh mesh = mesh_of(shapes::torus(40, 14));
  TileOptions o;
  o.max_rounds = 2;
  try {
    grow_tiles(mesh, o);
    FAIL() << "expected a TopologyError";
  } catch (const TopologyError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("2 rounds"), std::string::npos) << what;
    EXPECT_NE(what.find(" at "), std::string::npos) << what;
  }
  o.max_rounds = 500;
  o.max_corners = 2;
  EXPECT_THROW(grow_tiles(mesh, o), TopologyError);
}

TEST(GrowTiles, bounds_report_which_bound_and_the_failing_places) {
  const SurfaceMesh mesh = mesh_of(shapes::torus(40, 14));
  auto bound_of = [&](const TileOptions& o) {
    try {
      grow_tiles(mesh, o);
    } catch (const TileGrowthError& e) {
      EXPECT_FALSE(e.failures().empty());
      for (const GrowthFailure& g : e.failures()) {
        EXPECT_TRUE(g.face.valid() || g.vertex.valid());
        EXPECT_TRUE(!g.face.valid() || g.face.index() < mesh.n_faces());
        EXPECT_TRUE(!g.vertex.valid() || g.vertex.index() < mesh.n_vertices());
      }
      return e.bound();
    }
    ADD_FAILURE() << "expected a TileGrowthError";
    return GrowthBound::no_free_face;
  };
  TileOptions o;
  o.max_rounds = 2;
  EXPECT_EQ(bound_of(o), GrowthBound::rounds);
  o.max_rounds = 500;
  o.max_corners = 2;
  EXPECT_EQ(bound_of(o), GrowthBound::corners);
}

TEST(GrowTiles, a_handle_one_face_thick_runs_out_of_faces_at_the_crowded_vertices) {
  // Given a genus-1 plate one cell thick, the tiles around its hole shrink to single faces and
  // still more than four meet at a vertex: growth stops, naming those vertices.
  const SurfaceMesh mesh = mesh_of(shapes::holed_plate(1, 1));
  try {
    grow_tiles(mesh);
    FAIL() << "expected a TileGrowthError";
  } catch (const TileGrowthError& e) {
    EXPECT_EQ(e.bound(), GrowthBound::no_free_face) << e.what();
    ASSERT_FALSE(e.failures().empty());
    const GrowthFailure& first = e.failures().front();
    EXPECT_EQ(first.condition, CornerReason::more_than_four);
    ASSERT_TRUE(first.vertex.valid());
    EXPECT_NE(std::string(e.what()).find("vertex " + std::to_string(first.vertex.value())), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace meshfit
