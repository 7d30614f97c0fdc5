// Size-aware corners (TileOptions::max_tile_radius) and crease corners (creases.h) on shapes made in
// code, whose sizes and features are known.

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "meshfit/layout/patch_layout.h"
#include "meshfit/layout/rough_layout.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/segmentation/creases.h"
#include "meshfit/segmentation/dual_graph.h"
#include "meshfit/segmentation/grow_tiles.h"
#include "meshfit/segmentation/validate_tiles.h"

namespace meshfit {
namespace {

constexpr double pi = 3.14159265358979323846;

SurfaceMesh mesh_of(const PolygonSoup& soup) { return build_mesh_or_throw(soup).mesh; }

double diagonal(const SurfaceMesh& m) {
  Vec3 lo = m.position(Vertex(0)), hi = lo;
  for (const Vec3& p : m.positions()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

double area(const SurfaceMesh& m) {
  double a = 0;
  for (std::size_t f = 0; f < m.n_faces(); ++f) a += m.face_area(Face(f));
  return a;
}

std::size_t count_reason(const TilePartition& p, CornerReason r) {
  return static_cast<std::size_t>(std::count_if(p.corners.begin(), p.corners.end(), [&](const Corner& c) { return c.reason == r; }));
}

//! The largest dual-graph distance from a face to its tile's site, computed independently of growth.
double largest_tile_radius(const SurfaceMesh& mesh, const TilePartition& p) {
  const DualGraph g = build_dual_graph(mesh);
  double worst = 0;
  for (std::size_t t = 0; t < p.n_tiles(); ++t) {
    MultiSourceDijkstra d(g);
    std::vector<std::int32_t> changed;
    const std::int32_t site = p.site(TileId(t)).value();
    d.add_sources(std::span<const std::int32_t>(&site, 1), changed);
    for (std::size_t f = 0; f < mesh.n_faces(); ++f)
      if (p.tile_of_face[f] == TileId(t)) worst = std::max(worst, d.distance(static_cast<std::int32_t>(f)));
  }
  return worst;
}

TEST(TileSize, a_sphere_gets_tiles_of_bounded_radius_and_enough_of_them) {
  // Given a unit sphere and a largest tile radius of 0.1 x the diagonal (0.35 on the surface)
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(4));
  TileOptions o;
  o.max_tile_radius = 0.1;
  const TilePartition p = grow_tiles(mesh, o);
  EXPECT_TRUE(validate_tiles(mesh, p).valid()) << validate_tiles(mesh, p).summary();
  // Then no face is farther from its site than that (dual-graph paths are at least geodesic) ...
  const double r = 0.1 * diagonal(mesh);
  EXPECT_LE(largest_tile_radius(mesh, p), r * (1 + 1e-12));
  // ... so each tile lies in a geodesic disk of radius r, whose area on the unit sphere is
  // 2 pi (1 - cos r): at least area / that many tiles.
  const double disk = 2 * pi * (1 - std::cos(r));
  EXPECT_GE(static_cast<double>(p.n_tiles()), area(mesh) / disk);
  EXPECT_GT(count_reason(p, CornerReason::size), 0u);
  // Without the bound, far fewer tiles and some larger than r.
  const TilePartition coarse = grow_tiles(mesh);
  EXPECT_LT(coarse.n_tiles(), p.n_tiles());
  EXPECT_GT(largest_tile_radius(mesh, coarse), r);
}

//! Tiles with a largest radius of 0.08 x the diagonal, the corner cap high enough for the size
//! corners to reach it; checks the tiles and that bound.
TilePartition bounded_tiles(const SurfaceMesh& mesh) {
  TileOptions o;
  o.max_tile_radius = 0.08;
  o.max_corners = mesh.n_faces();  // not the default cap of #F / 8, half of which size corners may use
  const TilePartition p = grow_tiles(mesh, o);
  EXPECT_TRUE(validate_tiles(mesh, p).valid()) << validate_tiles(mesh, p).summary();
  EXPECT_LE(largest_tile_radius(mesh, p), 0.08 * diagonal(mesh) * (1 + 1e-12));
  EXPECT_GT(count_reason(p, CornerReason::size), 0u);
  return p;
}

TEST(TileSize, a_torus_and_a_plane_keep_valid_tiles_of_bounded_radius_and_their_rough_layout) {
  for (const PolygonSoup& soup : {shapes::torus(64, 24), shapes::plane_grid(40, 40)}) {
    SCOPED_TRACE(soup.source);
    const auto mesh = std::make_shared<const SurfaceMesh>(mesh_of(soup));
    const TilePartition p = bounded_tiles(*mesh);
    // And the rough layout of them is valid, one corner per tile.
    const RoughLayout r = build_rough_layout(mesh, p);
    for (const LayoutViolation& v : validate_layout(r.layout)) ADD_FAILURE() << v.message;
    EXPECT_EQ(r.corner_of_tile.size(), p.n_tiles());
  }
}

TEST(TileSize, the_open_cylinders_bounded_tiles_get_a_rough_layout_after_a_recovery_pass) {
  // On the open cylinder the bounded tiles are valid, but tiles along the boundary loops are too
  // thin to own a boundary vertex for their corner: the layout alone stops there, naming the
  // place, and segment_layout refines the mesh around it and lays the tiles out again.
  const auto mesh = std::make_shared<const SurfaceMesh>(mesh_of(shapes::open_cylinder(48, 24)));
  const TilePartition p = bounded_tiles(*mesh);
  try {
    build_rough_layout(mesh, p);
    ADD_FAILURE() << "the layout of the open cylinder's bounded tiles builds without refinement: check it as the torus's above";
  } catch (const RoughLayoutError& e) {
    EXPECT_FALSE(e.vertices().empty() && e.faces().empty()) << "no place named: " << e.what();
  }
  SegmentLayoutOptions o;
  o.tiles.tiles.max_tile_radius = 0.08;
  o.tiles.tiles.max_corners = mesh->n_faces();
  const SegmentedLayout s = segment_layout(mesh, o);
  for (const LayoutViolation& v : validate_layout(s.rough.layout)) ADD_FAILURE() << v.message;
  EXPECT_EQ(s.rough.corner_of_tile.size(), s.tiled.tiles.n_tiles());
  EXPECT_TRUE(validate_tiles(*s.tiled.mesh, s.tiled.tiles).valid());
  EXPECT_NEAR(area(*s.tiled.mesh), area(*mesh), 1e-9 * area(*mesh));
}

TEST(TileSize, the_face_count_limit_caps_the_size_corners) {
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(3));  // 1280 faces
  TileOptions o;
  o.max_tile_radius = 0.02;
  o.min_tile_faces = 100;
  const TilePartition p = grow_tiles(mesh, o);
  EXPECT_TRUE(validate_tiles(mesh, p).valid());
  // Seed and size corners stop at #F / 100; the topology may add a few more.
  EXPECT_LE(count_reason(p, CornerReason::seed) + count_reason(p, CornerReason::size), mesh.n_faces() / 100);
}

TEST(TileSize, same_options_give_the_same_partition) {
  const SurfaceMesh mesh = mesh_of(shapes::torus(48, 16));
  TileOptions o;
  o.max_tile_radius = 0.07;
  o.seed = 7;
  const TilePartition a = grow_tiles(mesh, o), b = grow_tiles(mesh, o);
  EXPECT_EQ(a.tile_of_face, b.tile_of_face);
  ASSERT_EQ(a.n_tiles(), b.n_tiles());
  for (std::size_t t = 0; t < a.n_tiles(); ++t) EXPECT_EQ(a.corners[t].face, b.corners[t].face);
}

TEST(TileSize, bad_values_are_input_errors) {
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(1));
  for (double bad : {-0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    TileOptions o;
    o.max_tile_radius = bad;
    EXPECT_THROW(grow_tiles(mesh, o), InvalidInputError) << bad;
    o = {};
    o.min_tile_faces = bad;
    EXPECT_THROW(grow_tiles(mesh, o), InvalidInputError) << bad;
    o = {};
    o.crease_spacing = bad;
    EXPECT_THROW(grow_tiles(mesh, o), InvalidInputError) << bad;
  }
  EXPECT_THROW(find_creases(mesh, 0), InvalidInputError);
  EXPECT_THROW(find_creases(mesh, 180), InvalidInputError);
}

TEST(Creases, a_box_has_twelve_crease_lines_meeting_at_its_eight_corners) {
  // holed_plate(0, ...) is a closed box: its edges are creases (90 degrees), its faces are flat.
  const SurfaceMesh mesh = mesh_of(shapes::holed_plate(0, 4));
  const Creases c = find_creases(mesh, 30);
  std::vector<Vertex> meeting;
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    EXPECT_TRUE(c.degree[v] == 0 || c.degree[v] == 2 || c.degree[v] == 3) << v;
    if (c.degree[v] == 3) meeting.push_back(Vertex(v));
  }
  ASSERT_EQ(meeting.size(), 8u);
  // Those are the box's corners: each has an extreme coordinate on every axis.
  Vec3 lo = mesh.position(Vertex(0)), hi = lo;
  for (const Vec3& p : mesh.positions()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (const Vertex v : meeting)
    for (int a = 0; a < 3; ++a) EXPECT_TRUE(mesh.position(v)[a] == lo[a] || mesh.position(v)[a] == hi[a]);
  // A flat grid has none.
  EXPECT_EQ(find_creases(mesh_of(shapes::plane_grid(8, 8)), 10).n_crease_edges, 0u);
}

TEST(Creases, corners_go_where_creases_meet_and_along_them_and_the_layout_puts_its_corners_there) {
  const SurfaceMesh mesh = mesh_of(shapes::holed_plate(0, 6));
  const Creases c = find_creases(mesh, 30);
  const double d = diagonal(mesh);
  const std::vector<CreaseCorner> ends = crease_corners(mesh, c, std::numeric_limits<double>::max());
  EXPECT_EQ(ends.size(), 8u);
  const std::vector<CreaseCorner> sampled = crease_corners(mesh, c, 0.1 * d);
  EXPECT_GT(sampled.size(), ends.size());
  for (const CreaseCorner& k : sampled) {
    EXPECT_GT(c.degree[k.vertex.index()], 0);
    const auto vs = mesh.vertices(k.face);
    EXPECT_TRUE(std::find(vs.begin(), vs.end(), k.vertex) != vs.end());
  }

  // Tiles grown from them: the rough layout's corners include the eight box corners.
  TileOptions o;
  o.crease_angle = 30;
  const TilePartition p = grow_tiles(mesh, o);
  EXPECT_TRUE(validate_tiles(mesh, p).valid()) << validate_tiles(mesh, p).summary();
  EXPECT_EQ(count_reason(p, CornerReason::seed), 0u);
  EXPECT_GE(count_reason(p, CornerReason::crease), 8u);
  const auto shared = std::make_shared<const SurfaceMesh>(mesh);
  const RoughLayout r = build_rough_layout(shared, p);
  std::size_t found = 0;
  for (const CreaseCorner& k : ends)
    for (const LayoutCorner& lc : r.layout.corners()) found += lc.alive && lc.point.is_vertex() && lc.point.vertex == k.vertex;
  EXPECT_EQ(found, 8u);
}

}  // namespace
}  // namespace meshfit
