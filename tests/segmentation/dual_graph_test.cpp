// The dual graph and the incremental multi-source Dijkstra.

#include "meshfit/segmentation/dual_graph.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {

TEST(DualGraph, neighbours_are_symmetric_with_centroid_costs) {
  const SurfaceMesh mesh = build_mesh_or_throw(shapes::open_cylinder(12, 5)).mesh;
  const DualGraph g = build_dual_graph(mesh);
  ASSERT_EQ(g.n_faces(), mesh.n_faces());
  std::size_t boundary = 0;
  for (std::size_t k = 0; k < g.neighbors.size(); ++k) {
    const std::int32_t n = g.neighbors[k];
    if (n < 0) {
      ++boundary;
      continue;
    }
    const std::size_t f = k / 3;
    bool back = false;
    for (std::size_t j = 0; j < 3; ++j)
      back |= g.neighbors[3 * static_cast<std::size_t>(n) + j] == static_cast<std::int32_t>(f) &&
              g.costs[3 * static_cast<std::size_t>(n) + j] == g.costs[k];
    EXPECT_TRUE(back) << "face " << f << " -> " << n;
    EXPECT_NEAR(g.costs[k], (mesh.centroid(Face(f)) - mesh.centroid(Face(n))).norm(), 1e-15);
  }
  EXPECT_EQ(boundary, 2u * 12u);  // two boundary loops of 12 edges
}

TEST(MultiSourceDijkstra, incremental_equals_from_scratch) {
  const SurfaceMesh mesh = build_mesh_or_throw(shapes::torus(40, 16)).mesh;
  const DualGraph g = build_dual_graph(mesh);
  const std::vector<std::int32_t> sources{5, 300, 700, 701, 1100};
  MultiSourceDijkstra all(g), step(g);
  std::vector<std::int32_t> changed;
  all.add_sources(sources, changed);
  changed.clear();
  step.add_sources(std::span(sources).first(1), changed);
  EXPECT_TRUE(changed.empty());
  for (std::size_t i = 1; i < sources.size(); ++i) {
    changed.clear();
    step.add_sources(std::span(sources).subspan(i, 1), changed);
    EXPECT_FALSE(changed.empty());  // the new source took faces from an earlier one
  }
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    EXPECT_EQ(all.distance(static_cast<std::int32_t>(f)), step.distance(static_cast<std::int32_t>(f))) << f;
    EXPECT_EQ(all.source(static_cast<std::int32_t>(f)), step.source(static_cast<std::int32_t>(f))) << f;
  }
}

TEST(MultiSourceDijkstra, removing_sources_equals_never_adding_them) {
  const SurfaceMesh mesh = build_mesh_or_throw(shapes::torus(40, 16)).mesh;
  const DualGraph g = build_dual_graph(mesh);
  const std::vector<std::int32_t> kept{5, 700, 1100}, removed{300, 701, 702};
  MultiSourceDijkstra scratch(g), edited(g);
  std::vector<std::int32_t> changed;
  scratch.add_sources(kept, changed);
  std::vector<std::int32_t> all = kept;
  all.insert(all.end(), removed.begin(), removed.end());
  edited.add_sources(all, changed);
  changed.clear();
  edited.remove_sources(removed, changed);
  std::sort(changed.begin(), changed.end());
  EXPECT_EQ(changed, (std::vector<std::int32_t>{5, 700, 1100}));  // each took faces of a removed cell
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    EXPECT_EQ(scratch.distance(static_cast<std::int32_t>(f)), edited.distance(static_cast<std::int32_t>(f))) << f;
    EXPECT_EQ(scratch.source(static_cast<std::int32_t>(f)), edited.source(static_cast<std::int32_t>(f))) << f;
  }
  // Removing and adding again is the state before.
  changed.clear();
  edited.add_sources(removed, changed);
  MultiSourceDijkstra again(g);
  again.add_sources(all, changed);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) EXPECT_EQ(again.source(static_cast<std::int32_t>(f)), edited.source(static_cast<std::int32_t>(f))) << f;
}

TEST(MultiSourceDijkstra, distances_satisfy_the_shortest_path_equations) {
  const SurfaceMesh mesh = build_mesh_or_throw(shapes::icosphere(3)).mesh;
  const DualGraph g = build_dual_graph(mesh);
  MultiSourceDijkstra d(g);
  std::vector<std::int32_t> changed;
  d.add_sources(std::vector<std::int32_t>{0, 333}, changed);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const auto fi = static_cast<std::int32_t>(f);
    if (d.source(fi) == fi) {
      EXPECT_EQ(d.distance(fi), 0.0);
      continue;
    }
    double best = 1e300;
    for (std::size_t j = 0; j < 3; ++j) {
      const std::int32_t n = g.neighbors[3 * f + j];
      best = std::min(best, d.distance(n) + g.costs[3 * f + j]);
      EXPECT_LE(d.distance(fi), d.distance(n) + g.costs[3 * f + j]);
    }
    EXPECT_EQ(d.distance(fi), best);
  }
}

}  // namespace
}  // namespace meshfit
