#include "meshfit/export/deviation_ply.h"
#include "meshfit/fit/deviation.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <mutex>

#include "export_check.h"
#include "meshfit/core/error.h"
#include "meshfit/mesh/read_mesh.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using test::cube_network;
using test::fit_test_network;

TEST(Deviation, is_the_distance_to_the_own_patches_and_matches_the_fit_report) {
  auto net = cube_network(6, true);
  const FitResult fit = fit_patches(net.mesh, net.input, {.control_points = 6});
  const auto d = vertex_deviation(net.mesh, net.input, fit.network);
  ASSERT_EQ(d.size(), net.mesh.n_vertices());
  const auto patches = vertex_patches(net.mesh, net.input);
  double max = 0;
  for (std::size_t v = 0; v < d.size(); ++v) {
    double expected = 1e300;
    for (const std::size_t p : patches[v]) expected = std::min(expected, closest_point(fit.network.patches[p], net.mesh.positions()[v], deviation_projection()).distance);
    EXPECT_EQ(d[v], expected) << "vertex " << v;
    max = std::max(max, d[v]);
  }
  // The fit measures its points the same way (corners and curve points on their curve): never farther.
  EXPECT_LE(max, fit.report.max_distance * (1 + 1e-9));
  EXPECT_GT(max, 0.0);
}

TEST(Deviation, vertex_patches_count_the_patches_around_each_vertex) {
  const auto net = cube_network(4, false);
  const auto patches = vertex_patches(net.mesh, net.input);
  std::size_t corners = 0;
  for (const auto& list : patches) {
    ASSERT_GE(list.size(), 1u);
    ASSERT_LE(list.size(), 3u);
    corners += list.size() == 3;
  }
  EXPECT_EQ(corners, 8u);
}

TEST(Deviation, does_not_depend_on_the_thread_count) {
  const auto f = fit_test_network(cube_network(8, true));
  std::vector<double> one, many;
  {
    const tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = vertex_deviation(f.mesh, f.input, f.network);
  }
  many = vertex_deviation(f.mesh, f.input, f.network);
  EXPECT_EQ(one, many);
}

TEST(Deviation, reports_progress_without_changing_the_result) {
  const auto f = fit_test_network(cube_network(8, true));
  std::mutex m;
  std::vector<double> seen;
  const auto with = vertex_deviation(f.mesh, f.input, f.network, deviation_projection(), [&](double x) {
    const std::lock_guard<std::mutex> lock(m);
    seen.push_back(x);
  });
  EXPECT_EQ(with, vertex_deviation(f.mesh, f.input, f.network));
  ASSERT_GE(seen.size(), 50u);  // about every 1 % of the vertices
  EXPECT_EQ(*std::max_element(seen.begin(), seen.end()), 1.0);
  for (const double x : seen) EXPECT_TRUE(x > 0.0 && x <= 1.0) << x;
}

TEST(Deviation, colour_scale) {
  using C = std::array<std::uint8_t, 3>;
  EXPECT_EQ(deviation_color(0, 2), (C{0, 0, 255}));
  EXPECT_EQ(deviation_color(0.5, 2), (C{0, 255, 255}));
  EXPECT_EQ(deviation_color(1, 2), (C{0, 255, 0}));
  EXPECT_EQ(deviation_color(1.5, 2), (C{255, 255, 0}));
  EXPECT_EQ(deviation_color(2, 2), (C{255, 0, 0}));
  EXPECT_EQ(deviation_color(2.001, 2), (C{255, 0, 255}));
  EXPECT_EQ(deviation_color(0.25, 2), (C{0, 128, 255}));
}

TEST(Deviation, ply_holds_the_mesh_colours_and_distances) {
  const test::TempDir dir;
  const auto f = fit_test_network(cube_network(3, true));
  const auto d = vertex_deviation(f.mesh, f.input, f.network);
  const double scale = *std::max_element(d.begin(), d.end()) / 2;
  write_deviation_ply(dir / "dev.ply", f.mesh, d, scale);
  const PolygonSoup back = read_mesh(dir / "dev.ply");
  EXPECT_EQ(back.n_vertices(), f.mesh.n_vertices());
  EXPECT_EQ(back.n_faces(), f.mesh.n_faces());
  const std::string text = test::read_file(dir / "dev.ply");
  const std::string header = text.substr(0, text.find("end_header"));
  EXPECT_NE(header.find("property uchar red"), std::string::npos);
  EXPECT_NE(header.find("property double deviation"), std::string::npos);
  // The binary vertex records: 3 doubles, 3 colour bytes, the distance.
  const std::size_t record = 3 * 8 + 3 + 8;
  const std::size_t start = text.find("end_header\n") + 11;
  for (std::size_t v = 0; v < d.size(); ++v) {
    double stored = 0;
    std::memcpy(&stored, text.data() + start + v * record + 27, 8);
    EXPECT_EQ(stored, d[v]);
    const auto c = deviation_color(d[v], scale);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(static_cast<std::uint8_t>(text[start + v * record + 24 + k]), c[k]);
  }
}

TEST(Deviation, ply_refuses_bad_arguments) {
  const test::TempDir dir;
  const auto f = fit_test_network(cube_network(2, true));
  const std::vector<double> d(f.mesh.n_vertices(), 0.1);
  EXPECT_THROW(write_deviation_ply(dir / "a.ply", f.mesh, d, 0.0), InvalidInputError);
  EXPECT_THROW(write_deviation_ply(dir / "a.ply", f.mesh, {0.1}, 1.0), InvalidInputError);
  auto neg = d;
  neg[3] = -1;
  EXPECT_THROW(write_deviation_ply(dir / "a.ply", f.mesh, neg, 1.0), InvalidInputError);
  EXPECT_THROW(write_deviation_ply(dir / "no" / "a.ply", f.mesh, d, 1.0), IoError);
}

}  // namespace
}  // namespace meshfit
