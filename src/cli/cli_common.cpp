#include "cli_common.h"

#include <sys/resource.h>

#include <map>
#include <sstream>

#include "meshfit/core/atomic_file.h"
#include "meshfit/core/error.h"
#include "meshfit/segmentation/corners.h"

namespace meshfit::cli {

namespace {
nlohmann::json quality_json(const QuadQuality& q) {
  return {{"quads", q.quads}, {"angle_min", q.angle_min}, {"angle_max", q.angle_max}, {"angle_median", q.angle_median},
          {"side_ratio_max", q.ratio_max}, {"side_ratio_median", q.ratio_median}};
}
}  // namespace

nlohmann::json quadrangulate_json(const QuadrangulateReport& r) {
  return {{"triangles_before", r.triangles_before}, {"quads_before", r.quads_before}, {"pairs_merged", r.pairs_merged},
          {"triangles_walked", r.triangles_walked}, {"triangles_to_boundary", r.triangles_to_boundary}, {"quads_walked", r.quads_walked}, {"triangles_split", r.triangles_split},
          {"quads_split_two", r.quads_split_two}, {"quads_split_four", r.quads_split_four}, {"quads_after", r.quads_after},
          {"smoothed", r.smoothed}, {"embedded_patches", r.embedded_patches}, {"quality_before", quality_json(r.before)},
          {"quality_after", quality_json(r.after)}};
}

void InputOptions::add_to(CLI::App& app) {
  app.add_option("INPUT", input, "mesh file (.obj .off .ply .stl) or shape:NAME for a built-in shape")->required();
  app.add_flag("--repair", repair, "split non-manifold vertices into one vertex per fan instead of refusing the mesh");
}

LoadOptions InputOptions::load_options() const {
  LoadOptions o;
  o.build.split_non_manifold_vertices = repair;
  return o;
}

namespace {

std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

void ProgressArgs::add_to(CLI::App& app) {
  CLI::Option* q = app.add_flag("-q,--quiet", quiet, "no progress and no summary");
  app.add_flag("--progress", force,
               "draw the stage progress on stderr even when it is not a terminal (for a log), with every whole percent")
      ->excludes(q);
}

CLI::Option* SegmentationArgs::add_to(CLI::App& app, bool with_corners) {
  CLI::Option* corners_option =
      with_corners ? app.add_option("--corners", corners, "corner points: lines of 'x y z' (# comments) or JSON {\"corners\": [[x,y,z],...]}")
                   : nullptr;
  app.add_option("--corner-tolerance", corner_tolerance,
                 "largest distance of a corner point from the mesh (default 1e-3 x bounding-box diagonal)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed for the face picked in components without corners")->capture_default_str();
  const std::map<std::string, DiskTest> tests{{"exact", DiskTest::exact}, {"paper", DiskTest::paper}};
  app.add_option("--disk-test", disk_test, "exact (default) or paper (the paper's literal test)")
      ->transform(CLI::CheckedTransformer(tests, CLI::ignore_case));
  app.add_option("--max-refinements", max_refinements,
                 "refine the mesh (midpoint splits) at most this many times where the tiles, and again where the curves, run out of room; 0: never "
                 "(and no working mesh)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--no-smooth", no_smooth, "keep every curve's shortest path (no plane smoothing, Fig. 2)");
  app.add_flag("--no-walk", no_walk,
               "quadrangulation: split each triangle left over by the pairing into three quads, with strips of splits through the "
               "quads beyond, instead of joining two such triangles through the quads between them (or walking one to the mesh "
               "boundary)");
  app.add_option("--patch-size", patch_size,
                 "largest tile radius (distance over the surface from a tile's site), as a fraction of the bounding-box diagonal: "
                 "more corners are added by farthest-point sampling until no face is farther; 0: only the corners the topology needs "
                 "(default " + number_text(default_patch_size) + ", or 0 with --corners)");
  app.add_option("--min-patch-faces", min_patch_faces,
                 "--patch-size adds no corner once there is a tile per this many faces (finer tiles than the mesh's data "
                 "fit worse); 0: no limit")
      ->capture_default_str();
  app.add_option("--working-edge", working_edge,
                 "segment on a working mesh with no edge longer than this fraction of the patch size (long edges split at their "
                 "midpoints, so it lies on the input surface); 0: on the input itself")
      ->capture_default_str();
  app.add_option("--crease-angle", crease_angle,
                 "put corners where creases (edges whose faces' normals differ by more than this many degrees) meet or end, "
                 "and along them every 2 x --patch-size; 0: off (default " + number_text(default_crease_angle) + ", or 0 with --corners)");
  return corners_option;
}

SegmentLayoutOptions SegmentationArgs::options() const {
  // Out-of-range values are bad input (exit 3), said before any work.
  const double size = patch_size.value_or(corners.empty() ? default_patch_size : 0.0);
  const double angle = crease_angle.value_or(corners.empty() ? default_crease_angle : 0.0);
  if (!(size >= 0 && size <= 10))
    throw InvalidInputError("--patch-size " + number_text(size) + ": expected a fraction of the diagonal in [0, 10] (0: off)");
  if (!(min_patch_faces >= 0 && min_patch_faces <= 1e9))
    throw InvalidInputError("--min-patch-faces " + number_text(min_patch_faces) + ": expected a number of faces >= 0 (0: no limit)");
  if (!(working_edge >= 0 && working_edge <= 1e6))
    throw InvalidInputError("--working-edge " + number_text(working_edge) + ": expected a fraction of the patch size >= 0 (0: off)");
  if (!(angle == 0 || (angle > 0 && angle < 180)))
    throw InvalidInputError("--crease-angle " + number_text(angle) + ": expected degrees in (0, 180), or 0 for off");
  SegmentLayoutOptions o;
  o.tiles.tiles.seed = seed;
  o.tiles.tiles.disk_test = disk_test;
  o.tiles.tiles.max_tile_radius = size;
  o.tiles.tiles.crease_angle = angle;
  o.tiles.tiles.min_tile_faces = min_patch_faces;
  o.tiles.max_refinements = max_refinements;
  o.tiles.snap.tolerance = corner_tolerance;
  if (!corners.empty()) o.tiles.corners = read_corner_points(corners);  // IoError (exit 3) for a missing file
  o.layout.smooth = !no_smooth;
  o.max_layout_refinements = max_refinements;
  o.working_edge = working_edge;
  return o;
}

QuadrangulateOptions SegmentationArgs::quadrangulate_options() const {
  QuadrangulateOptions o;
  o.walk_triangles = !no_walk;
  return o;
}

std::vector<SegmentLayoutOptions> SegmentationArgs::fallbacks(const SegmentLayoutOptions& first) const {
  std::vector<SegmentLayoutOptions> result;
  SegmentLayoutOptions o = first;
  if (!crease_angle && o.tiles.tiles.crease_angle > 0) {
    o.tiles.tiles.crease_angle = 0;
    result.push_back(o);
  }
  if (!patch_size && o.tiles.tiles.max_tile_radius > 0) {
    o.tiles.tiles.max_tile_radius = 0;
    result.push_back(o);
  }
  return result;
}

nlohmann::json problems_json(const BuildResult& build) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : build.problems) {
    const char* action = p.action == ProblemAction::refused ? "refused" : p.action == ProblemAction::repaired ? "repaired" : "noted";
    a.push_back({{"kind", problem_name(p.kind)}, {"action", action}, {"count", p.count}, {"first", p.first_faces}, {"message", p.message}});
  }
  return a;
}

std::size_t peak_rss_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;  // Linux reports kilobytes
}

void write_json_file(const std::string& path, const nlohmann::json& j) { write_file_atomically(path, j.dump(2) + "\n"); }

}  // namespace meshfit::cli
