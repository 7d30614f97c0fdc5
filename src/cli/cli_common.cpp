#include "cli_common.h"

#include <map>
#include <sstream>

namespace meshfit::cli {

void InputOptions::add_to(CLI::App& app) {
  app.add_option("INPUT", input, "mesh file (.obj .off .ply .stl) or shape:NAME for a built-in shape")->required();
  app.add_flag("--repair", repair,
               "instead of refusing the mesh: cut it along edges of 3 or more faces into manifold sheets (each oriented on its own, "
               "fitted as a shell of its own) and split non-manifold vertices into one vertex per fan");
}

LoadOptions InputOptions::load_options() const {
  LoadOptions o;
  o.build.set_repair(repair);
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

CLI::Option* add_segmentation_options(CLI::App& app, SegmentationSettings& settings, bool with_corners) {
  using S = SegmentationSettings;
  CLI::Option* corners_option =
      with_corners ? app.add_option("--corners", settings.corners, "corner points: lines of 'x y z' (# comments) or JSON {\"corners\": [[x,y,z],...]}")
                   : nullptr;
  app.add_option("--corner-tolerance", settings.corner_tolerance,
                 "largest distance of a corner point from the mesh (default 1e-3 x bounding-box diagonal)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", settings.seed, "seed for the face picked in components without corners")->capture_default_str();
  const std::map<std::string, DiskTest> tests{{"exact", DiskTest::exact}, {"paper", DiskTest::paper}};
  app.add_option("--disk-test", settings.disk_test, "exact (default) or paper (the paper's literal test)")
      ->transform(CLI::CheckedTransformer(tests, CLI::ignore_case));
  app.add_option("--max-refinements", settings.max_refinements,
                 "refine the mesh (midpoint splits) at most this many times where the tiles, and again where the curves, run out of room; 0: never "
                 "(and no working mesh)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--no-smooth", settings.no_smooth, "keep every curve's shortest path (no plane smoothing, Fig. 2)");
  app.add_flag("--no-walk", settings.no_walk,
               "quadrangulation: split each triangle left over by the pairing into three quads, with strips of splits through the "
               "quads beyond, instead of joining two such triangles through the quads between them (or walking one to the mesh "
               "boundary)");
  app.add_option("--patch-size", settings.patch_size,
                 "largest tile radius (distance over the surface from a tile's site), as a fraction of the bounding-box diagonal: "
                 "more corners are added by farthest-point sampling until no face is farther; 0: only the corners the topology needs "
                 "(default " + number_text(S::default_patch_size) + ", or 0 with --corners)");
  app.add_option("--min-patch-faces", settings.min_patch_faces,
                 "--patch-size adds no corner once there is a tile per this many faces (finer tiles than the mesh's data "
                 "fit worse); 0: no limit")
      ->capture_default_str();
  app.add_option("--working-edge", settings.working_edge,
                 "segment on a working mesh with no edge longer than this fraction of the patch size (long edges split at their "
                 "midpoints, so it lies on the input surface); 0: on the input itself")
      ->capture_default_str();
  app.add_option("--crease-angle", settings.crease_angle,
                 "put corners where creases (edges whose faces' normals differ by more than this many degrees) meet or end, "
                 "and along them every 2 x --patch-size; 0: off (default " + number_text(S::default_crease_angle) + ", or 0 with --corners)");
  return corners_option;
}

}  // namespace meshfit::cli
