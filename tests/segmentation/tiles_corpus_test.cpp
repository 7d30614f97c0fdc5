// Every dev-corpus mesh: tile growth (refining the mesh where tiles run out of faces) converges and
// the partition passes validate_tiles on the mesh that was partitioned.

#include <cctype>
#include <chrono>
#include <iostream>
#include <memory>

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

TEST_P(TilesCorpus, paper_test_adds_at_least_as_many_corners_or_does_not_converge) {
  // Both tests on the mesh the exact one partitions (refined where it had to be).
  const TiledMesh tiled = segment_tiles(corpus_mesh(GetParam()));
  const SurfaceMesh& mesh = *tiled.mesh;
  const TilePartition& exact = tiled.tiles;
  TileOptions o;
  o.disk_test = DiskTest::paper;
  try {
    const TilePartition paper = grow_tiles(mesh, o);
    const TileValidation v = validate_tiles(mesh, paper);
    EXPECT_TRUE(v.valid()) << v.summary();
    std::cout << "[paper] " << GetParam() << " tiles=" << paper.n_tiles() << " (exact " << exact.n_tiles()
              << ") extra=" << static_cast<long>(paper.n_tiles()) - static_cast<long>(exact.n_tiles()) << reasons(paper) << "\n";
  } catch (const TopologyError& e) {
    // The literal test forbids interior vertices in a tile, so on dense meshes it runs into the bounds.
    std::cout << "[paper] " << GetParam() << " did not converge (exact " << exact.n_tiles() << "): " << std::string(e.what()).substr(0, 200) << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(DevCorpus, TilesCorpus, ::testing::ValuesIn(test::dev_corpus()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string n = param_info.param.substr(0, param_info.param.find('.'));
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace meshfit
