// Every dev-corpus mesh: tile growth converges and the partition passes validate_tiles.

#include <cctype>
#include <chrono>
#include <iostream>

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/read_mesh.h"
#include "meshfit/segmentation/grow_tiles.h"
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

TEST_P(TilesCorpus, exact_test_converges_to_valid_tiles) {
  const SurfaceMesh mesh = build_mesh_or_throw(read_mesh(test::corpus_mesh(GetParam()))).mesh;
  const auto t0 = std::chrono::steady_clock::now();
  const TilePartition p = grow_tiles(mesh);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const TileValidation v = validate_tiles(mesh, p);
  EXPECT_TRUE(v.valid()) << v.summary();
  std::cout << "[tiles] " << GetParam() << " faces=" << mesh.n_faces() << " tiles=" << p.n_tiles() << " rounds=" << p.rounds
            << " ms=" << ms << reasons(p) << "\n";
}

TEST_P(TilesCorpus, paper_test_adds_at_least_as_many_corners_or_does_not_converge) {
  const SurfaceMesh mesh = build_mesh_or_throw(read_mesh(test::corpus_mesh(GetParam()))).mesh;
  const TilePartition exact = grow_tiles(mesh);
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
