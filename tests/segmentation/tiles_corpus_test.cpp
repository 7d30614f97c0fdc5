// Every dev-corpus mesh: tile growth (refining the mesh where tiles run out of faces) converges and
// the partition passes validate_tiles on the mesh that was partitioned.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/read_mesh.h"
#include "meshfit/segmentation/grow_tiles.h"
#include "meshfit/segmentation/segment_tiles.h"
#include "meshfit/segmentation/validate_tiles.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

class TilesCorpus : public ::testing::TestWithParam<std::string> {};

std::string reasons(const TilePartition& p) {
  std::array<int, n_corner_reasons> n{};
  for (const auto& c : p.corners) ++n[static_cast<std::size_t>(c.reason)];
  std::string s;
  for (int r = 0; r < n_corner_reasons; ++r)
    if (n[static_cast<std::size_t>(r)]) s += std::string(" ") + corner_reason_name(static_cast<CornerReason>(r)) + "=" + std::to_string(n[static_cast<std::size_t>(r)]);
  return s;
}

std::shared_ptr<const SurfaceMesh> corpus_mesh(const std::string& name) {
  return std::make_shared<const SurfaceMesh>(build_mesh_or_throw(read_mesh(test::corpus_mesh(name))).mesh);
}

TEST_P(TilesCorpus, exact_test_converges_to_valid_tiles) {
  const auto input = corpus_mesh(GetParam());
  const auto t0 = std::chrono::steady_clock::now();
  const TiledMesh r = segment_tiles(input);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const TileValidation v = validate_tiles(*r.mesh, r.tiles);
  EXPECT_TRUE(v.valid()) << v.summary();
  ASSERT_EQ(r.face_origin.size(), r.mesh->n_faces());
  if (r.refinements == 0) {
    EXPECT_EQ(r.mesh, input);
  } else {
    EXPECT_GT(r.mesh->n_faces(), input->n_faces());
  }
  const TilePartition& p = r.tiles;
  std::cout << "[tiles] " << GetParam() << " faces=" << input->n_faces() << " tiles=" << p.n_tiles() << " rounds=" << p.rounds
            << " refinements=" << r.refinements << " refined_faces=" << r.refined_faces << " faces_after=" << r.mesh->n_faces()
            << " ms=" << ms << reasons(p) << "\n";
}

// The paper's literal disk test (a face whose three vertices are in the tile is refused) never lets
// a tile close the fan around a vertex, so a tile can have no interior vertex; on these meshes that
// needs more tiles than faces allow. On the mesh the exact test partitions, the literal test stops
// at the corner bound with non-disk corners still missing, and even without that bound it runs out
// of faces to put corners on: a comparison of corner counts has nothing to compare here (the small
// grid of GrowTiles.paper_disk_test_adds_more_corners_than_the_exact_one has it).
TEST_P(TilesCorpus, paper_test_does_not_converge_where_the_exact_test_does) {
  const TiledMesh tiled = segment_tiles(corpus_mesh(GetParam()));
  const SurfaceMesh& mesh = *tiled.mesh;
  EXPECT_TRUE(validate_tiles(mesh, tiled.tiles).valid());
  auto paper_error = [&](std::size_t max_corners) -> std::optional<TileGrowthError> {
    TileOptions o;
    o.disk_test = DiskTest::paper;
    o.max_corners = max_corners;
    try {
      grow_tiles(mesh, o);
    } catch (const TileGrowthError& e) {
      return e;
    }
    return std::nullopt;
  };
  // With the default bounds: the corner bound, with non-disk corners still failing;
  const auto bounded = paper_error(0);
  ASSERT_TRUE(bounded) << "the paper's test converged on " << GetParam() << ": compare its corners with the exact test's";
  EXPECT_EQ(bounded->bound(), GrowthBound::corners) << bounded->what();
  EXPECT_TRUE(std::any_of(bounded->failures().begin(), bounded->failures().end(),
                          [](const GrowthFailure& f) { return f.condition == CornerReason::non_disk; }))
      << bounded->what();
  // with as many corners allowed as there are faces: no face left for a corner.
  const auto unbounded = paper_error(mesh.n_faces());
  ASSERT_TRUE(unbounded) << "the paper's test converged on " << GetParam() << ": compare its corners with the exact test's";
  EXPECT_EQ(unbounded->bound(), GrowthBound::no_free_face) << unbounded->what();
}

INSTANTIATE_TEST_SUITE_P(DevCorpus, TilesCorpus, ::testing::ValuesIn(test::dev_corpus()), test::CorpusTestName{});

}  // namespace
}  // namespace meshfit
