// `meshfit fit` with default options on corpus meshes: the default segmentation (size and crease
// corners, docs/defaults.md) and its fallbacks.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/fit_check.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

test::CliResult fit(const std::string& mesh, const test::TempDir& dir, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"fit", test::corpus_mesh(mesh).string(), "-o", (dir / "out.step").string(), "--report",
                                   (dir / "r.json").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const test::CliResult r = test::run_cli(args);
  if (r.exit_code == 0) {  // what was written, measured by the independent checker
    const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
    test::expect_step_matches_fit(dir / "out.step", test::check_mesh_from_file(test::corpus_mesh(mesh)), j["patches"].get<std::size_t>(),
                                  j["deviation"]["max_relative"].get<double>());
  }
  return r;
}

TEST(FitDefaults, fandisk_is_fitted_within_half_a_percent_with_no_options) {
  // The paper's segmentation alone (no size or crease corners) gives 2 patches, 5% of the diagonal off.
  test::TempDir dir;
  const auto r = fit("fandisk.off", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  EXPECT_LT(j["deviation"]["max"].get<double>() / j["diagonal"].get<double>(), 5e-3);
  EXPECT_TRUE(j["segmentation_fallbacks"].empty());
}

TEST(FitFairness, rounds_raise_the_weight_where_the_surface_bulges_and_take_the_bulges_out) {
  // The plain fit comes up to 4-5 times as far from the mesh between its points as its points are
  // from it (fandisk's surface 2.25 % of the diagonal off, its points 0.46 %; cow 2.2 % and 0.54 %).
  // The fairness rounds raise the weight of those patches until the two directions agree within 2x
  // (fandisk 0.60 % / 0.52 %, 0.27 of the plain fit's larger one; cow 1.24 % / 0.66 %, 0.56).
  for (const char* mesh : {"fandisk.off", "cow.off"}) {
    SCOPED_TRACE(mesh);
    test::TempDir plain_dir, fair_dir, one_thread_dir;
    ASSERT_EQ(fit(mesh, plain_dir).exit_code, 0);
    ASSERT_EQ(fit(mesh, fair_dir, {"--fairness-rounds", "6"}).exit_code, 0);
    const auto plain = nlohmann::json::parse(test::read_file(plain_dir / "r.json"));
    const auto fair = nlohmann::json::parse(test::read_file(fair_dir / "r.json"));
    const auto two_sided = [](const nlohmann::json& j) {
      return std::max(j["deviation"]["max_relative"].get<double>(), j["surface_to_mesh"]["max_relative"].get<double>());
    };
    EXPECT_EQ(plain["fairness"]["rounds"], 0);
    EXPECT_GT(fair["fairness"]["rounds"].get<int>(), 0);
    EXPECT_GT(fair["fairness"]["raised_patches"].get<int>(), 0);
    EXPECT_LT(two_sided(fair), 0.6 * two_sided(plain)) << two_sided(fair) << " vs " << two_sided(plain);
    EXPECT_LE(fair["surface_to_mesh"]["max_relative"].get<double>(), 2 * fair["deviation"]["max_relative"].get<double>());
    std::size_t raised = 0;
    for (const auto& p : fair["per_patch"]) raised += p["fairness_scale"].get<double>() > 1;
    EXPECT_EQ(raised, fair["fairness"]["raised_patches"].get<std::size_t>());
    // Deterministic whatever the thread count.
    ASSERT_EQ(fit(mesh, one_thread_dir, {"--fairness-rounds", "6", "--threads", "1"}).exit_code, 0);
    const auto one_thread = nlohmann::json::parse(test::read_file(one_thread_dir / "r.json"));
    for (const char* key : {"fairness", "deviation", "surface_to_mesh", "per_patch"}) EXPECT_EQ(one_thread[key], fair[key]) << key;
  }
}

TEST(FitDefaults, bunny00s_triangles_are_all_paired_or_walked_and_its_quads_left_whole) {
  // The default segmentation gives 164 triangles and 3 quads. A matching that stopped short of the
  // maximum once left two triangles over, whose three-quad splits ran on through every quad (342
  // patches, angles down to 9 degrees). Pairing all of them leaves two corners inside two patches
  // (doublets, where the fit folds); the pairing that keeps every corner in three patches leaves
  // four triangles, walked together through the quads between them, and no more doublets.
  test::TempDir dir;
  const auto r = fit("bunny00.off", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  const auto& q = j["quadrangulation"];
  EXPECT_TRUE(q["corners_kept_in_three"].get<bool>());
  EXPECT_EQ(q["triangles_split"].get<int>(), 0);
  EXPECT_EQ(2 * q["pairs_merged"].get<int>() + q["triangles_walked"].get<int>(), q["triangles_before"].get<int>());
  EXPECT_EQ(j["patches"].get<int>(), q["pairs_merged"].get<int>() + q["triangles_walked"].get<int>() / 2 + q["quads_before"].get<int>() -
                                          q["doublets_merged"].get<int>());
  EXPECT_LT(q["doublet_corners"].get<int>(), 2);
  EXPECT_LT(j["deviation"]["max"].get<double>() / j["diagonal"].get<double>(), 5e-3);
  EXPECT_EQ(j["flipped_faces"].get<int>(), 0);
}

TEST(FitDefaults, elephants_left_over_triangles_are_walked_together_unless_no_walk) {
  // The default segmentation leaves two triangles no pairing can match (quads between them).
  test::TempDir walked, split;
  const auto a = fit("elephant.off", walked);
  const auto b = fit("elephant.off", split, {"--no-walk"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(test::read_file(walked / "r.json"));
  const auto jb = nlohmann::json::parse(test::read_file(split / "r.json"));
  const auto &qa = ja["quadrangulation"], &qb = jb["quadrangulation"];
  // Walked: the two joined through the quads between them, nothing split.
  EXPECT_EQ(qa["triangles_walked"].get<int>(), 2);
  EXPECT_GE(qa["quads_walked"].get<int>(), 1);
  EXPECT_EQ(qa["triangles_split"].get<int>(), 0);
  EXPECT_EQ(ja["patches"].get<int>(), qa["quads_before"].get<int>() + qa["pairs_merged"].get<int>() + 1);
  // --no-walk: split into three each, their strips splitting quads beyond.
  EXPECT_EQ(qb["triangles_walked"].get<int>(), 0);
  EXPECT_EQ(qb["triangles_split"].get<int>(), 2);
  EXPECT_GT(jb["patches"].get<int>(), ja["patches"].get<int>());
  // Both closed solids with no free edges.
  EXPECT_EQ(ja["shape"]["free_edges"].get<int>(), 0);
  EXPECT_EQ(jb["shape"]["free_edges"].get<int>(), 0);
}

TEST(FitDefaults, bunny00_is_fitted_with_its_hundreds_of_small_patches) {
  // Subdivided once, the default layout makes about 340 patches, many with a few hundred vertices:
  // their harmonic maps coarsen to levels of a dozen unknowns, where a Galerkin coarse row reaches
  // every column (an off-by-one write there once corrupted the heap and aborted this run).
  test::TempDir dir;
  const auto r = fit("bunny00.off", dir, {"--subdivide", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  EXPECT_GT(j["patches"].get<int>(), 200);
  EXPECT_LT(j["deviation"]["max"].get<double>() / j["diagonal"].get<double>(), 2e-3);
  EXPECT_EQ(j["flipped_faces"].get<int>(), 0);
}

TEST(FitDefaults, crease_corners_that_crowd_a_coarse_mesh_get_a_working_mesh_not_a_fallback) {
  // joint.off (not in the dev set, same package): its crease corners leave tiles without a vertex
  // for their corner and curves without room on the input; the working mesh gives them room, so no
  // corners are given up, by default or asked for explicitly.
  for (std::vector<std::string> extra : {std::vector<std::string>{}, std::vector<std::string>{"--crease-angle", "45", "--patch-size", "0.1"}}) {
    test::TempDir dir;
    // C0: the bound is the segmentation's (the G1 fit of joint.off is above it, a known failure in
    // the corpus classification).
    extra.insert(extra.end(), {"--continuity", "c0"});
    const auto r = fit("joint.off", dir, extra);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
    EXPECT_TRUE(j["segmentation_fallbacks"].empty()) << j["segmentation_fallbacks"].dump();
    EXPECT_GT(j["working_mesh"]["faces"].get<std::size_t>(), j["faces"].get<std::size_t>());
    EXPECT_FALSE(j["working_mesh"]["because"].get<std::string>().empty());
    EXPECT_LT(j["deviation"]["max"].get<double>() / j["diagonal"].get<double>(), 0.01);
  }
}

// The report says where the largest normal jump across a smooth curve is, and how many corners
// the quads leave inside only two patches (where such jumps come from; femur keeps a few). Both
// are checked against the written network: the corner count from its patches' sides, the place
// against the curve list.
TEST(FitDefaults, the_report_names_the_largest_smooth_jump_and_the_corners_inside_two_patches) {
  test::TempDir dir;
  const auto r = fit("femur.off", dir, {"-o", (dir / "net.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  const auto net = nlohmann::json::parse(test::read_file(dir / "net.json"));
  // Patches around each corner, and whether a curve with one side (the mesh boundary) ends there.
  std::map<int, std::pair<int, int>> curve_ends;
  for (const auto& c : net["curves"]) curve_ends[c["id"].get<int>()] = {c["start"].get<int>(), c["end"].get<int>()};
  std::map<int, std::set<std::size_t>> around;
  std::map<int, int> sides_per_curve;
  for (std::size_t p = 0; p < net["patches"].size(); ++p)
    for (const auto& side : net["patches"][p]["sides"]) {
      const int k = side[0].get<int>();
      ++sides_per_curve[k];
      around[curve_ends.at(k).first].insert(p);
      around[curve_ends.at(k).second].insert(p);
    }
  std::set<int> on_boundary;
  for (const auto& [k, n] : sides_per_curve)
    if (n == 1) on_boundary.insert(curve_ends.at(k).first), on_boundary.insert(curve_ends.at(k).second);
  std::size_t in_two = 0;
  for (const auto& [c, patches] : around) in_two += patches.size() == 2 && !on_boundary.count(c);
  EXPECT_EQ(j["quadrangulation"]["doublet_corners"].get<std::size_t>(), in_two);
  const auto& c = j["continuity"];
  ASSERT_TRUE(c["smooth_max_curve"].is_number());
  bool found = false;
  for (const auto& curve : c["curves"])
    if (curve["curve"] == c["smooth_max_curve"]) {
      found = true;
      EXPECT_EQ(curve["kind"], "smooth");
      EXPECT_DOUBLE_EQ(curve["max_jump"].get<double>(), c["smooth_max"].get<double>());
    }
  EXPECT_TRUE(found);
  // The place is on the surface, near the mesh (a vertex within 5 % of the diagonal).
  const test::CheckMesh mesh = test::check_mesh_from_file(test::corpus_mesh("femur.off"));
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& q : mesh.points) {
    double d2 = 0;
    for (int i = 0; i < 3; ++i) d2 += std::pow(q[static_cast<std::size_t>(i)] - c["smooth_max_point"][static_cast<std::size_t>(i)].get<double>(), 2);
    nearest = std::min(nearest, std::sqrt(d2));
  }
  EXPECT_LT(nearest, 0.05 * j["diagonal"].get<double>());
}

}  // namespace
}  // namespace meshfit
