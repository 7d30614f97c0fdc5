// Tiles and their dual layout in one call, refining the mesh where it is too coarse; on every
// dev-corpus mesh the layout is valid and has the topology of the surface.

#include "meshfit/layout/segment_layout.h"
#include "meshfit/layout/layout_json.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <Eigen/Geometry>

#include "meshfit/core/error.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/mesh/mesh_info.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/pipeline/fit_job.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

double area(const SurfaceMesh& m) {
  double a = 0;
  for (std::size_t f = 0; f < m.n_faces(); ++f) a += m.face_area(Face(f));
  return a;
}

// The layout is valid, one corner per tile, and corners - curves + patches is the Euler
// characteristic of the surface; refinement kept the surface.
void expect_valid(const std::shared_ptr<const SurfaceMesh>& input, const SegmentedLayout& s) {
  const PatchLayout& layout = s.rough.layout;
  for (const auto& v : validate_layout(layout)) ADD_FAILURE() << v.message;
  EXPECT_EQ(layout.n_alive_corners(), s.tiled.tiles.n_tiles());
  long chi = 0;
  for (const auto& c : compute_mesh_info(*input).components) chi += c.euler_characteristic;
  EXPECT_EQ(static_cast<long>(layout.n_alive_corners()) - static_cast<long>(layout.n_alive_curves()) +
                static_cast<long>(layout.n_alive_patches()),
            chi);
  EXPECT_NEAR(area(*s.tiled.mesh), area(*input), 1e-9 * area(*input));
  // The patches cover the surface: their areas add up to the mesh's.
  const CutLayout cut = layout.cut();
  std::vector<double> patch_area(layout.patches().size(), 0.0);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) patch_area[cut.face_patch[f].index()] += cut.mesh.face_area(Face(f));
  double total = 0;
  for (std::size_t p = 0; p < patch_area.size(); ++p) {
    EXPECT_GT(patch_area[p], 0.0) << "patch " << p;
    total += patch_area[p];
  }
  EXPECT_NEAR(total, area(*input), 1e-9 * area(*input));
  // Smoothing never makes a curve much longer than the path it replaced.
  ASSERT_EQ(s.rough.report.length_ratios.size(), s.rough.report.smoothed);
  for (double ratio : s.rough.report.length_ratios) EXPECT_LE(ratio, 1.2);
  // The layout file round-trips exactly.
  const nlohmann::json j = layout_to_json(layout);
  EXPECT_EQ(layout_to_json(layout_from_json(j, s.tiled.mesh, "round trip")).dump(), j.dump());
  EXPECT_EQ(s.tiled.face_origin.size(), s.tiled.mesh->n_faces());
  for (Face f : s.tiled.face_origin) EXPECT_LT(f.index(), input->n_faces());
}

}  // namespace

TEST(SegmentLayout, coarse_handles_are_refined_until_the_layout_fits) {
  // Tubes three or four faces around: too thin for tiles and curves as they are.
  for (const PolygonSoup& soup : {shapes::torus(40, 3), shapes::torus(40, 4), shapes::holed_plate(2, 1)}) {
    SCOPED_TRACE(soup.source);
    const auto mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(soup).mesh);
    const SegmentedLayout s = segment_layout(mesh);
    expect_valid(mesh, s);
    if (soup.n_faces() == 240) {
      EXPECT_GT(s.tiled.mesh->n_faces(), mesh->n_faces());  // torus(40, 3) needs it
    }
  }
}

TEST(SegmentLayout, many_small_holes_closer_together_than_the_tiles) {
  // Spheres with holes of 5 or 6 edges a few edges apart, with the default settings of `meshfit
  // fit`, and again with boundary fans from the start (TileOptions::boundary_fans, the recovery
  // when the paper's rules fail). A boundary tile whose arc is a single edge owns no boundary vertex
  // for its corner: that edge is split under the same tiles (RoughLayoutError::split_faces), where
  // growing again on a refined mesh gave other tiles with the same trouble (5 of the 12 failed so).
  for (const bool fans : {false, true}) {
    SCOPED_TRACE(fans ? "boundary fans" : "the paper's rules first");
    SegmentLayoutOptions o = SegmentationSettings{}.options();
    o.tiles.tiles.boundary_fans = fans;
    int laid_out = 0, with_fans = 0, split = 0, tried = 0;
    std::size_t fewest_holes = SIZE_MAX, most_holes = 0;
    for (const int spacing : {5, 6, 7})
      for (const std::uint64_t seed : {1, 2, 3, 4}) {
        const PolygonSoup soup = shapes::perforated_sphere(4, spacing, seed);
        SCOPED_TRACE("spacing " + std::to_string(spacing) + ", seed " + std::to_string(seed));
        const auto mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(soup).mesh);
        ++tried;
        const std::size_t holes = compute_mesh_info(*mesh).boundary_loops;
        fewest_holes = std::min(fewest_holes, holes);
        most_holes = std::max(most_holes, holes);
        try {
          const SegmentedLayout s = segment_layout(mesh, o);
          expect_valid(mesh, s);
          ++laid_out;
          with_fans += s.tiled.boundary_fans;
          split += s.split_passes > 0;
          if (!fans) EXPECT_EQ(s.tiled.boundary_fans, !s.boundary_fans_because.empty());
        } catch (const TopologyError& e) {
          if (!fans) ADD_FAILURE() << e.what();
          EXPECT_NE(std::string(e.what()).find(" at ("), std::string::npos) << "the message names no place: " << e.what();
        }
      }
    std::printf("%s: %zu to %zu holes: laid out %d of %d, %d with boundary fans, %d with split boundary edges\n",
                fans ? "fans" : "default", fewest_holes, most_holes, laid_out, tried, with_fans, split);
    // With boundary fans from the start one of them runs out of faces for a shared_boundary corner.
    EXPECT_GE(laid_out, fans ? tried - 1 : tried);
    EXPECT_EQ(with_fans, fans ? laid_out : 0);
    EXPECT_GT(split, 0);
  }
}

TEST(SegmentLayout, without_refinement_a_coarse_mesh_fails_clearly) {
  const auto mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(shapes::torus(40, 3)).mesh);
  SegmentLayoutOptions o;
  o.tiles.max_refinements = 0;
  o.max_layout_refinements = 0;
  try {
    segment_layout(mesh, o);
    FAIL() << "a torus 3 faces around cannot be laid out without refinement";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find(" at ("), std::string::npos) << "the message names no place: " << e.what();
  }
}

TEST(SegmentLayout, meshes_that_fit_are_not_refined) {
  const auto mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(shapes::icosphere(3)).mesh);
  const SegmentedLayout s = segment_layout(mesh);
  EXPECT_EQ(s.tiled.mesh.get(), mesh.get());
  EXPECT_EQ(s.layout_refinements, 0);
  expect_valid(mesh, s);
}

TEST(SegmentLayout, progress_is_monotone_ends_at_one_and_does_not_change_the_layout) {
  // Size and crease corners (every growth phase), on a mesh that fits and on coarse handles that
  // need refinement passes (the fraction goes on from where a failed pass stopped).
  SegmentLayoutOptions options;
  options.tiles.tiles.max_tile_radius = 0.1;
  options.tiles.tiles.crease_angle = 45;
  for (const PolygonSoup& soup : {shapes::icosphere(4), shapes::torus(40, 3), shapes::holed_plate(2, 1)}) {
    SCOPED_TRACE(soup.source);
    const auto mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(soup).mesh);
    // Given the same options without and with a callback
    const SegmentedLayout plain = segment_layout(mesh, options);
    std::vector<double> fractions;
    SegmentLayoutOptions reporting = options;
    reporting.progress = [&fractions](double f) { fractions.push_back(f); };
    // When both are segmented
    const SegmentedLayout reported = segment_layout(mesh, reporting);
    // Then the results are the same and the fractions are a progress
    test::expect_progress(fractions);
    EXPECT_EQ(reported.tiled.mesh->n_faces(), plain.tiled.mesh->n_faces());
    EXPECT_EQ(reported.tiled.tiles.tile_of_face, plain.tiled.tiles.tile_of_face);
    EXPECT_EQ(reported.tiled.refinements, plain.tiled.refinements);
    EXPECT_EQ(reported.layout_refinements, plain.layout_refinements);
    EXPECT_EQ(layout_to_text(reported.rough.layout), layout_to_text(plain.rough.layout));
  }
}

TEST(SegmentLayout, user_corners_at_vertices_become_corners_at_those_vertices) {
  // Given a wavy 40 x 40 grid and corner points exactly at its four corner vertices (on faces whose
  // centroids are nearer to the vertices next to them)
  const auto mesh = std::make_shared<const SurfaceMesh>(
      build_mesh_or_throw(shapes::height_field(40, 40, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); })).mesh);
  Vec3 lo = mesh->position(Vertex(0)), hi = lo;
  for (std::size_t v = 0; v < mesh->n_vertices(); ++v) lo = lo.cwiseMin(mesh->position(Vertex(v))), hi = hi.cwiseMax(mesh->position(Vertex(v)));
  std::vector<Vertex> wanted;
  SegmentLayoutOptions options;
  for (std::size_t v = 0; v < mesh->n_vertices(); ++v) {
    const Vec3& x = mesh->position(Vertex(v));
    if ((x.x() == lo.x() || x.x() == hi.x()) && (x.y() == lo.y() || x.y() == hi.y())) {
      wanted.emplace_back(v);
      options.tiles.corners.push_back({x, "corner " + std::to_string(v)});
    }
  }
  ASSERT_EQ(wanted.size(), 4u);
  // When it is segmented
  const SegmentedLayout s = segment_layout(mesh, options);
  // Then the layout's corners are those vertices
  expect_valid(mesh, s);
  std::vector<Vertex> got;
  for (const LayoutCorner& c : s.rough.layout.corners()) {
    ASSERT_TRUE(c.point.is_vertex());
    got.push_back(c.point.vertex);
  }
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, wanted);
}

//! The options `meshfit segment` and `meshfit fit` use by default.
SegmentLayoutOptions default_command_options() {
  SegmentLayoutOptions o;
  o.tiles.tiles.max_tile_radius = 0.1;
  o.tiles.tiles.crease_angle = 45;
  o.tiles.tiles.min_tile_faces = 200;
  return o;
}

std::shared_ptr<const SurfaceMesh> corpus_mesh(const std::string& name) {
  return std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(name).string()).build.mesh);
}

TEST(SegmentLayoutCorpus, meshes_too_coarse_for_their_tiles_get_a_working_mesh_and_a_valid_layout) {
  // Corpus meshes whose faces are large or long next to the tiles (an open pipe of long slivers,
  // a gear's teeth, boundary loops a few faces long): the working mesh and the recovery passes
  // give them room.
  for (const std::string name : {"pipe.off", "pinion.off", "blob.off", "pig.off", "double-torus-3-holes.off"}) {
    SCOPED_TRACE(name);
    const auto mesh = corpus_mesh(name);
    const SegmentedLayout s = segment_layout(mesh, default_command_options());
    expect_valid(mesh, s);
    EXPECT_GE(s.tiled.mesh->n_faces(), mesh->n_faces());
    // Bounded: far from the budget of 16 x the input's faces.
    EXPECT_LE(s.tiled.mesh->n_faces(), 16 * mesh->n_faces());
  }
}

TEST(SegmentLayoutCorpus, a_working_mesh_keeps_the_input_vertices_first) {
  const auto mesh = corpus_mesh("pipe.off");
  const SegmentedLayout s = segment_layout(mesh, default_command_options());
  ASSERT_GT(s.working_split_edges, 0u);
  for (std::size_t v = 0; v < mesh->n_vertices(); ++v) ASSERT_EQ(s.tiled.mesh->position(Vertex(v)), mesh->position(Vertex(v)));
}

TEST(SegmentLayoutCorpus, at_the_refinement_bound_the_error_names_the_place) {
  // The gear needs several recovery passes; allowed none, it stops with a topology error (exit 3
  // in the command) that says where, not an internal one.
  const auto mesh = corpus_mesh("pinion.off");
  SegmentLayoutOptions o = default_command_options();
  o.tiles.max_refinements = 0;
  o.max_layout_refinements = 0;
  try {
    segment_layout(mesh, o);
    FAIL() << "pinion.off was laid out without a refinement pass";
  } catch (const InternalError& e) {
    FAIL() << "internal error: " << e.what();
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find(" at ("), std::string::npos) << "the message names no place: " << e.what();
  }
}

//! `mesh` with its vertices and faces in a random order, each face starting at a random corner,
//! rotated and moved rigidly (a random rotation, a translation of the size of the mesh).
std::shared_ptr<const SurfaceMesh> shuffled(const SurfaceMesh& mesh, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::int32_t> order(mesh.n_vertices());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);  // order[new] = old
  std::vector<std::int32_t> new_of(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) new_of[static_cast<std::size_t>(order[i])] = static_cast<std::int32_t>(i);
  std::normal_distribution<double> normal;
  const Eigen::Quaterniond q = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
  const Eigen::Matrix3d rotation = q.toRotationMatrix();
  const Vec3 shift(normal(rng), normal(rng), normal(rng));
  std::vector<Vec3> positions(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) positions[i] = rotation * mesh.position(Vertex(order[i])) + shift;
  std::vector<std::array<std::int32_t, 3>> triangles;
  for (const auto& t : mesh.triangles()) {
    const int k = static_cast<int>(rng() % 3);
    triangles.push_back({new_of[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])], new_of[static_cast<std::size_t>(t[static_cast<std::size_t>((k + 1) % 3)])],
                         new_of[static_cast<std::size_t>(t[static_cast<std::size_t>((k + 2) % 3)])]});
  }
  std::shuffle(triangles.begin(), triangles.end(), rng);
  return std::make_shared<const SurfaceMesh>(SurfaceMesh::from_triangles(std::move(positions), std::move(triangles)));
}

TEST(SegmentLayoutCorpus, shuffled_and_moved_meshes_get_valid_layouts) {
  // Stress: the result must not depend on luck in the vertex or face order or the placement.
  for (const std::string name : {"pipe.off", "blob.off", "mushroom.off", "sphere966.off", "rotor.off"}) {
    const auto mesh = corpus_mesh(name);
    for (std::uint32_t seed : {1u, 2u}) {
      SCOPED_TRACE(name + " seed " + std::to_string(seed));
      const auto moved = shuffled(*mesh, seed);
      const SegmentedLayout s = segment_layout(moved, default_command_options());
      expect_valid(moved, s);
    }
  }
}

TEST(SegmentLayoutCorpus, every_dev_mesh_gets_a_valid_layout) {
  for (const std::string& name : test::dev_corpus()) {
    SCOPED_TRACE(name);
    const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(name).string()).build.mesh);
    const SegmentedLayout s = segment_layout(mesh);
    expect_valid(mesh, s);
    const RoughLayoutReport& r = s.rough.report;
    EXPECT_EQ(r.triangles + r.quads, s.rough.layout.n_alive_patches());
  }
}

}  // namespace meshfit
