// meshfit segment INPUT [--corners FILE] [--seed N] [--disk-test exact|paper] [--max-refinements N] --tiles OUT.ply [--report FILE]

#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "meshfit/mesh/write_mesh.h"
#include "meshfit/segmentation/corners.h"
#include "meshfit/segmentation/grow_tiles.h"
#include "meshfit/segmentation/segment_tiles.h"
#include "meshfit/segmentation/validate_tiles.h"

namespace meshfit::cli {
namespace {

struct SegmentArgs {
  InputOptions input;
  std::string corners;
  std::optional<double> corner_tolerance;
  std::uint64_t seed = TileOptions{}.seed;
  DiskTest disk_test = DiskTest::exact;
  int max_refinements = SegmentTilesOptions{}.max_refinements;
  std::string tiles;
  std::string report;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

//! A colour per tile: hues spaced by the golden angle, so neighbouring ids look different.
std::array<std::uint8_t, 3> tile_color(std::size_t tile) {
  const double h = std::fmod(static_cast<double>(tile) * 0.6180339887498949, 1.0) * 6.0;
  const double s = tile % 2 ? 0.55 : 0.8, v = tile % 3 == 1 ? 0.8 : 0.95;
  const double c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  auto byte = [&](double t) { return static_cast<std::uint8_t>(std::lround(255.0 * (t + m))); };
  return {byte(r), byte(g), byte(b)};
}

int run_segment(const SegmentArgs& args) {
  nlohmann::json seconds;
  const LoadedMesh loaded = load_mesh_or_throw(args.input.input, args.input.load_options());
  seconds["read"] = loaded.read_seconds;
  seconds["build"] = loaded.build_seconds;
  // Not owning: `loaded` outlives the result.
  const std::shared_ptr<const SurfaceMesh> input(std::shared_ptr<const SurfaceMesh>(), &loaded.build.mesh);

  SegmentTilesOptions options;
  options.tiles.seed = args.seed;
  options.tiles.disk_test = args.disk_test;
  options.max_refinements = args.max_refinements;
  options.snap.tolerance = args.corner_tolerance;
  if (!args.corners.empty()) {
    auto t0 = std::chrono::steady_clock::now();
    options.corners = read_corner_points(args.corners);
    seconds["corners"] = seconds_since(t0);
  }
  const std::size_t n_user = options.corners.size();

  // Tiles (snapping the corners, and refining the mesh where the tiles run out of faces).
  auto t0 = std::chrono::steady_clock::now();
  const TiledMesh tiled = segment_tiles(input, options);
  seconds["tiles"] = seconds_since(t0);
  const SurfaceMesh& mesh = *tiled.mesh;
  const TilePartition& tiles = tiled.tiles;

  t0 = std::chrono::steady_clock::now();
  const TileValidation validation = validate_tiles(mesh, tiles);
  seconds["validate"] = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  MeshAttributes attributes;
  std::vector<std::int32_t> ids(mesh.n_faces());
  attributes.face_colors.resize(mesh.n_faces());
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    ids[f] = tiles.tile_of_face[f].value();
    attributes.face_colors[f] = tile_color(tiles.tile_of_face[f].index());
  }
  attributes.face_ints.emplace_back("tile", std::move(ids));
  write_mesh(args.tiles, to_soup(mesh, loaded.source), {}, attributes);
  seconds["write"] = seconds_since(t0);

  std::array<std::size_t, n_corner_reasons> by_reason{};
  for (const auto& c : tiles.corners) ++by_reason[static_cast<std::size_t>(c.reason)];
  nlohmann::json reasons = nlohmann::json::object();
  for (int r = 0; r < n_corner_reasons; ++r) reasons[corner_reason_name(static_cast<CornerReason>(r))] = by_reason[static_cast<std::size_t>(r)];
  nlohmann::json sites = nlohmann::json::array();
  for (const auto& c : tiles.corners) sites.push_back({{"face", c.face.value()}, {"reason", corner_reason_name(c.reason)}, {"round", c.round}});

  if (!args.report.empty()) {
    nlohmann::json j;
    j["input"] = loaded.source;
    j["input_faces"] = input->n_faces();
    j["faces"] = mesh.n_faces();  // of the partitioned (written) mesh
    j["refinements"] = tiled.refinements;
    j["refined_faces"] = tiled.refined_faces;
    j["refined_because"] = tiled.refined_because;
    j["user_corners"] = n_user;
    j["seed"] = args.seed;
    j["disk_test"] = disk_test_name(args.disk_test);
    j["tiles"] = tiles.n_tiles();
    j["corners"] = tiles.corners.size();
    j["corners_by_reason"] = reasons;
    j["sites"] = sites;
    j["rounds"] = tiles.rounds;
    j["valid"] = validation.valid();
    nlohmann::json violations = nlohmann::json::array();
    for (const auto& v : validation.violations) violations.push_back({{"kind", v.kind}, {"message", v.message}});
    j["violations"] = violations;
    j["problems"] = problems_json(loaded.build);
    j["seconds"] = seconds;
    write_json_file(args.report, j);
  }
  if (tiled.refinements > 0)
    std::cout << "refined: " << tiled.refinements << " passes, " << tiled.refined_faces << " of " << input->n_faces()
              << " faces split, " << mesh.n_faces() << " faces now\n";
  std::cout << "tiles: " << tiles.n_tiles() << " (" << tiles.rounds << " rounds; corners:";
  for (int r = 0; r < n_corner_reasons; ++r)
    if (by_reason[static_cast<std::size_t>(r)]) std::cout << " " << corner_reason_name(static_cast<CornerReason>(r)) << " " << by_reason[static_cast<std::size_t>(r)];
  std::cout << ")\nwritten: " << args.tiles << "\n";
  if (!validation.valid()) {
    std::cerr << "meshfit: error: internal: the tiles break their invariants:\n" << validation.summary();
    return 1;
  }
  return 0;
}

}  // namespace

Command add_segment_command(CLI::App& parent) {
  auto args = std::make_shared<SegmentArgs>();
  CLI::App* app = parent.add_subcommand("segment", "Partition a mesh into disk-topology tiles (paper 2.1-2.2)");
  args->input.add_to(*app);
  app->add_option("--corners", args->corners, "corner points: lines of 'x y z' (# comments) or JSON {\"corners\": [[x,y,z],...]}")
      ->check(CLI::ExistingFile);
  app->add_option("--corner-tolerance", args->corner_tolerance,
                  "largest distance of a corner point from the mesh (default 1e-3 x bounding-box diagonal)")
      ->check(CLI::PositiveNumber);
  app->add_option("--seed", args->seed, "seed for the face picked in components without corners")->capture_default_str();
  const std::map<std::string, DiskTest> tests{{"exact", DiskTest::exact}, {"paper", DiskTest::paper}};
  app->add_option("--disk-test", args->disk_test, "exact (default) or paper (the paper's literal test)")
      ->transform(CLI::CheckedTransformer(tests, CLI::ignore_case));
  app->add_option("--max-refinements", args->max_refinements,
                  "refine the mesh (midpoint splits) at most this many times where the tiles run out of faces; 0: never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--tiles", args->tiles,
                  "output PLY: the partitioned mesh (refined if it had to be) with a colour and an int 'tile' per face")
      ->required();
  app->add_option("--report", args->report, "write a JSON report");
  return {app, [args] { return run_segment(*args); }};
}

}  // namespace meshfit::cli
