// validate_tiles on partitions made by hand: each broken invariant is reported by its kind.

#include "meshfit/segmentation/validate_tiles.h"

#include <cmath>
#include <functional>
#include <numbers>

#include <gtest/gtest.h>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {

SurfaceMesh mesh_of(const PolygonSoup& soup) { return build_mesh_or_throw(soup).mesh; }

//! Tile of each face from its centroid; the site of each tile is its first face.
TilePartition by_centroid(const SurfaceMesh& mesh, const std::function<int(const Vec3&)>& tile_of) {
  TilePartition p;
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const int t = tile_of(mesh.centroid(Face(f)));
    p.tile_of_face.push_back(TileId(t));
    if (static_cast<std::size_t>(t) >= p.corners.size()) p.corners.resize(static_cast<std::size_t>(t) + 1, {Face(), CornerReason::seed, 0, Vertex()});
    if (!p.corners[static_cast<std::size_t>(t)].face.valid()) p.corners[static_cast<std::size_t>(t)].face = Face(f);
  }
  return p;
}

//! Moves every tile's site to its first face with a mesh-boundary vertex, if it has one.
void sites_on_boundary(const SurfaceMesh& mesh, TilePartition& p) {
  std::vector<char> moved(p.n_tiles(), 0);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const auto t = p.tile_of_face[f].index();
    bool on_boundary = false;
    for (const Vertex v : mesh.vertices(Face(f))) on_boundary = on_boundary || mesh.is_boundary(v);
    if (on_boundary && !moved[t]) {
      p.corners[t].face = Face(f);
      moved[t] = 1;
    }
  }
}

bool has(const TileValidation& v, const std::string& kind) {
  for (const auto& x : v.violations)
    if (x.kind == kind) return true;
  return false;
}

TEST(ValidateTiles, three_sectors_of_a_disk_are_valid) {
  const SurfaceMesh mesh = mesh_of(shapes::plane_grid(20, 20));
  const auto p = by_centroid(mesh, [](const Vec3& c) {
    const double a = std::atan2(c.y() - 0.5, c.x() - 0.5) + std::numbers::pi;
    return std::min(2, static_cast<int>(a / (2 * std::numbers::pi / 3)));
  });
  auto q = p;
  sites_on_boundary(mesh, q);
  const auto v = validate_tiles(mesh, q);
  EXPECT_TRUE(v.valid()) << v.summary();
  // The first faces of the sectors are on the boundary already, except where they are not:
  EXPECT_EQ(validate_tiles(mesh, p).valid(), p.corners[0].face == q.corners[0].face && p.corners[1].face == q.corners[1].face &&
                                                 p.corners[2].face == q.corners[2].face);
}

TEST(ValidateTiles, one_tile_on_a_sphere_is_not_a_disk) {
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(2));
  const auto v = validate_tiles(mesh, by_centroid(mesh, [](const Vec3&) { return 0; }));
  EXPECT_TRUE(has(v, "euler")) << v.summary();
  EXPECT_TRUE(has(v, "boundary_loops")) << v.summary();
  EXPECT_TRUE(has(v, "few_tile_vertices")) << v.summary();
}

TEST(ValidateTiles, a_band_is_an_annulus_and_its_chains_are_closed) {
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(3));
  const auto v = validate_tiles(mesh, by_centroid(mesh, [](const Vec3& c) { return c.z() > 0.5 ? 0 : c.z() < -0.5 ? 2 : 1; }));
  EXPECT_TRUE(has(v, "euler")) << v.summary();
  EXPECT_TRUE(has(v, "closed_chain")) << v.summary();
}

TEST(ValidateTiles, a_disk_cut_in_two_has_too_few_tile_vertices) {
  const SurfaceMesh mesh = mesh_of(shapes::plane_grid(10, 10));
  const auto v = validate_tiles(mesh, by_centroid(mesh, [](const Vec3& c) { return c.x() < 0.5 ? 0 : 1; }));
  EXPECT_TRUE(has(v, "few_tile_vertices")) << v.summary();
  EXPECT_FALSE(has(v, "euler")) << v.summary();
}

TEST(ValidateTiles, disconnected_and_pinched_tiles) {
  const SurfaceMesh mesh = mesh_of(shapes::plane_grid(10, 10));
  // Checkerboard of 2x2 blocks: tile 0 is the black blocks (touching at corners), tile 1 the white ones.
  const auto p = by_centroid(mesh, [](const Vec3& c) {
    return (static_cast<int>(c.x() * 2) + static_cast<int>(c.y() * 2)) % 2;
  });
  const auto v = validate_tiles(mesh, p);
  EXPECT_TRUE(has(v, "disconnected")) << v.summary();
  EXPECT_TRUE(has(v, "pinched_vertex")) << v.summary();
}

TEST(ValidateTiles, six_sectors_meet_at_more_than_four) {
  const SurfaceMesh mesh = mesh_of(shapes::plane_grid(20, 20));
  const auto v = validate_tiles(mesh, by_centroid(mesh, [](const Vec3& c) {
    const double a = std::atan2(c.y() - 0.5, c.x() - 0.5) + std::numbers::pi;
    return std::min(5, static_cast<int>(a / (2 * std::numbers::pi / 6)));
  }));
  EXPECT_TRUE(has(v, "more_than_four")) << v.summary();
}

TEST(ValidateTiles, two_tiles_sharing_two_chains) {
  const SurfaceMesh mesh = mesh_of(shapes::plane_grid(16, 16));
  // A "C" (tile 0) around a centre (tile 2), with tile 1 in its mouth touching both arms.
  const auto v = validate_tiles(mesh, by_centroid(mesh, [](const Vec3& c) {
    if (c.y() < 0.25 || c.y() > 0.75 || c.x() < 0.25) return 0;
    return c.x() > 0.75 ? 1 : 2;
  }));
  EXPECT_TRUE(has(v, "shared_chains")) << v.summary();
}

TEST(ValidateTiles, boundary_rules) {
  const SurfaceMesh mesh = mesh_of(shapes::plane_grid(16, 16));
  // Four quadrants with sites on the boundary are valid; moving a site inside breaks the site rule.
  auto p = by_centroid(mesh, [](const Vec3& c) { return c.x() < 0.5 ? (c.y() < 0.5 ? 0 : 1) : (c.y() < 0.5 ? 2 : 3); });
  sites_on_boundary(mesh, p);
  EXPECT_TRUE(validate_tiles(mesh, p).valid()) << validate_tiles(mesh, p).summary();
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const Vec3 c = mesh.centroid(Face(f));
    if (p.tile_of_face[f] == TileId(0) && c.x() > 0.3 && c.y() > 0.3) p.corners[0].face = Face(f);
  }
  const auto v = validate_tiles(mesh, p);
  EXPECT_TRUE(has(v, "boundary_site")) << v.summary();
  // A tile meeting the boundary in two arcs: a strip across the disk between two others.
  const auto w = validate_tiles(mesh, by_centroid(mesh, [](const Vec3& c) {
    return c.x() < 0.4 ? 0 : c.x() < 0.6 ? 1 : (c.y() < 0.5 ? 2 : 3);
  }));
  EXPECT_TRUE(has(w, "boundary_arcs")) << w.summary();
}

TEST(ValidateTiles, wrong_sizes_and_ids) {
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(1));
  TilePartition p;
  EXPECT_TRUE(has(validate_tiles(mesh, p), "face_count"));
  p.tile_of_face.assign(mesh.n_faces(), TileId(1));
  p.corners = {{Face(0), CornerReason::seed, 0, Vertex()}};
  EXPECT_TRUE(has(validate_tiles(mesh, p), "tile_id"));
}

}  // namespace
}  // namespace meshfit
