// The editor and `meshfit fit` run one pipeline (fit_layout): the same layout and options give
// bitwise the same network, deviation, subdivisions and quadrangulation through either.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "meshfit/export/network_json.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/load_mesh.h"
#include "support/test_support.h"
#include "viewer/view_fit.h"
#include "viewer/view_session.h"

namespace meshfit {
namespace {

struct ParityCase {
  std::vector<std::string> cli_options;
  view::ViewFitOptions view_options;
};

TEST(ViewCliParity, the_same_layout_and_options_give_the_same_fit) {
  // Given fandisk (creases, triangles left by the pairing) and its layout from `meshfit segment`,
  test::TempDir dir;
  const std::string mesh_file = test::corpus_mesh("fandisk.off").string();
  const std::string layout_file = (dir / "layout.json").string();
  const test::CliResult segmented = test::run_cli({"segment", mesh_file, "-o", layout_file, "-q"});
  ASSERT_EQ(segmented.exit_code, 0) << segmented.err;
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(mesh_file).build.mesh);
  const view::ViewSession session = view::ViewSession::from_layout(mesh, load_layout(layout_file, mesh));

  const std::vector<ParityCase> cases{
      {{"--control-points", "6"}, {.control_points = 6}},
      {{"--no-walk", "--corrections", "3", "--relaxation", "1.5"}, {.corrections = 3, .relaxation = 1.5, .walk = false}},
      {{"--control-points", "6", "--fairness-rounds", "2"}, {.control_points = 6, .fairness_rounds = 2}},
      // A tolerance the first fit misses: the layout is subdivided with n fixed, then n raised.
      {{"--control-points", "4", "--tolerance", "2e-3", "--max-control-points", "6", "--max-subdivisions", "1"},
       {.control_points = 4, .tolerance = 2e-3, .max_control_points = 6, .max_subdivisions = 1}},
  };
  for (const ParityCase& c : cases) {
    SCOPED_TRACE(nlohmann::json(c.cli_options).dump());
    // when the CLI fits it,
    std::vector<std::string> args{"fit", mesh_file, "--layout", layout_file, "-o", (dir / "cli.json").string(),
                                  "--report", (dir / "report.json").string(), "-q"};
    args.insert(args.end(), c.cli_options.begin(), c.cli_options.end());
    const test::CliResult r = test::run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json report = nlohmann::json::parse(test::read_file(dir / "report.json"));
    // and the editor fits the same layout,
    const auto fit = view::fit_view(session.current_ptr(), c.view_options);
    write_network_json(dir / "view.json", fit->result.network, fit->input.patch_sides);
    // then the networks are the same bytes, and so are the figures both report.
    EXPECT_EQ(test::read_file(dir / "cli.json"), test::read_file(dir / "view.json"));
    EXPECT_EQ(report["deviation"]["max"].get<double>(), fit->deviation.max);
    EXPECT_EQ(report["deviation"]["rms"].get<double>(), fit->deviation.rms);
    EXPECT_EQ(report["deviation"]["vertices"].get<std::size_t>(), fit->deviation_vertices);
    EXPECT_EQ(report["subdivisions"].get<int>(), fit->subdivisions);
    EXPECT_EQ(report["control_points"].get<int>(), fit->result.report.control_points);
    EXPECT_EQ(report["quadrangulation"]["pairs_merged"].get<std::size_t>(), fit->quadrangulation.pairs_merged);
    EXPECT_EQ(report["quadrangulation"]["triangles_split"].get<std::size_t>(), fit->quadrangulation.triangles_split);
    EXPECT_EQ(report["patches"].get<std::size_t>(), fit->input.n_patches());
  }
}

}  // namespace
}  // namespace meshfit
