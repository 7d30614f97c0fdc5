// meshfit segment INPUT [--corners FILE] [--seed N] [--disk-test exact|paper] [--max-refinements N]
//                 [-o LAYOUT.json] [--tiles OUT.ply] [--colored OUT.ply] [--curves OUT.obj] [--no-smooth] [--quads]
//                 [--patch-size S] [--min-patch-faces F] [--crease-angle A] [--report FILE]

#include <algorithm>
#include <array>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.h"
#include "meshfit/core/stopwatch.h"
#include "meshfit/core/error.h"
#include "meshfit/core/palette.h"
#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/layout/patch_layout.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/rough_layout.h"
#include "meshfit/mesh/mesh_hash.h"
#include "meshfit/mesh/write_mesh.h"
#include "meshfit/segmentation/corners.h"
#include "meshfit/segmentation/grow_tiles.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/segmentation/segment_tiles.h"
#include "meshfit/segmentation/validate_tiles.h"
#include "progress.h"

namespace meshfit::cli {
namespace {

struct SegmentArgs {
  InputOptions input;
  SegmentationArgs segmentation;
  bool quads = false;   // quadrangulate the automatic layout
  std::string layout;   // -o
  std::string tiles;
  std::string colored;
  std::string curves;
  std::string report;
  std::string edits;
  ProgressArgs progress;
  //! The layout is built only for the outputs that need it; --tiles alone stops after the tiles.
  bool wants_layout() const { return !layout.empty() || !colored.empty() || !curves.empty() || !edits.empty(); }
};

//! The layout and what was derived from it, when the outputs ask for one.
struct LayoutResult {
  RoughLayout rough;
  std::optional<CutLayout> cut;  //!< empty when cutting failed (the violations say why)
  std::vector<std::string> violations;
};

LayoutResult check_layout(RoughLayout rough, nlohmann::json& seconds) {
  LayoutResult result;
  result.rough = std::move(rough);

  // Validated before anything is written; a layout built from valid tiles that breaks its
  // invariants is a bug (exit 1), reported with every violation.
  auto t0 = std::chrono::steady_clock::now();
  const PatchLayout& layout = result.rough.layout;
  try {
    result.cut = layout.cut();
  } catch (const TopologyError& e) {
    result.violations.push_back(std::string("cut: ") + e.what());
  }
  seconds["cut"] = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  for (const LayoutViolation& v : validate_layout(layout, result.cut ? &*result.cut : nullptr)) result.violations.push_back(v.message);
  seconds["validate"] = seconds["validate"].get<double>() + seconds_since(t0);
  return result;
}

std::pair<std::size_t, std::size_t> patch_counts(const PatchLayout& layout) {
  std::size_t triangles = 0, quads = 0;
  for (const Patch& p : layout.patches())
    if (p.alive) (p.is_triangle() ? triangles : quads) += 1;
  return {triangles, quads};
}


void write_colored(const std::string& path, const PatchLayout& layout, const CutLayout& cut, const std::string& source) {
  MeshAttributes attributes;
  std::vector<std::int32_t> ids(cut.mesh.n_faces());
  attributes.face_colors.resize(cut.mesh.n_faces());
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) {
    const PatchId p = cut.face_patch[f];
    ids[f] = p.value();
    attributes.face_colors[f] = patch_color(p.index(), layout.patch(p).is_triangle());
  }
  attributes.face_ints.emplace_back("patch", std::move(ids));
  write_mesh(path, to_soup(cut.mesh, source), {}, attributes);
}

void write_curves(const std::string& path, const PatchLayout& layout, const CutLayout& cut) {
  std::vector<std::vector<Vec3>> polylines;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < layout.curves().size(); ++k) {
    if (!layout.curves()[k].alive) continue;
    std::vector<Vec3>& line = polylines.emplace_back();
    for (const Vertex v : cut.curve_vertices[k]) line.push_back(cut.mesh.position(v));
    names.push_back("curve_" + std::to_string(k));
  }
  write_polylines_obj(path, polylines, names);
}

int run_segment(const SegmentArgs& args) {
  nlohmann::json seconds;
  Progress progress(args.progress.quiet, args.progress.force);
  progress.stage("read");
  const LoadedMesh loaded = load_mesh_or_throw(args.input.input, args.input.load_options());
  seconds["read"] = loaded.read_seconds;
  seconds["build"] = loaded.build_seconds;
  // Not owning: `loaded` outlives the result.
  const std::shared_ptr<const SurfaceMesh> input(std::shared_ptr<const SurfaceMesh>(), &loaded.build.mesh);

  auto t0 = std::chrono::steady_clock::now();
  SegmentLayoutOptions layout_options = args.segmentation.options();  // reads the corner file
  if (!args.segmentation.corners.empty()) seconds["corners"] = seconds_since(t0);
  const SegmentTilesOptions& options = layout_options.tiles;
  const std::size_t n_user = options.corners.size();
  std::optional<EditScript> script;
  if (!args.edits.empty()) script = read_edit_script(args.edits);  // before the work: a bad script is exit 3 at once

  // Tiles (snapping the corners, and refining the mesh where the tiles run out of faces), and the
  // layout when an output needs it (refining again where the layout has no room).
  t0 = std::chrono::steady_clock::now();
  std::optional<SegmentedLayout> segmented;
  TiledMesh tiles_only;
  std::size_t working_split_edges = 0;
  progress.stage("segment");
  if (args.wants_layout()) {
    if (progress.enabled()) layout_options.progress = [&progress](double f) { progress.fraction(f); };
    segmented = segment_layout(input, layout_options);  // TopologyError: exit 3
    layout_options.progress = {};                       // an edit below that segments the whole mesh again reports nothing
    seconds["tiles"] = segmented->tiles_seconds;
    working_split_edges = segmented->working_split_edges;
    seconds["layout"] = segmented->layout_seconds;
  } else {
    SegmentTilesOptions tile_options = options;
    if (progress.enabled()) tile_options.progress = [&progress](double f) { progress.fraction(f); };
    // As segment_layout does: the input with a few refinement passes, else the working mesh.
    WorkingMesh working = working_mesh_for(input, layout_options);
    bool on_input = working.mesh == input;
    if (!on_input && layout_options.input_refinements >= 0) {
      SegmentTilesOptions first = tile_options;
      first.max_refinements = std::min(first.max_refinements, layout_options.input_refinements);
      try {
        tiles_only = segment_tiles(input, first);
        on_input = true;
      } catch (const TopologyError&) {
      }
    }
    if (working.mesh == input) {
      tiles_only = segment_tiles(input, tile_options);
    } else if (!on_input) {
      working_split_edges = working.split_edges;
      tiles_only = segment_tiles(working.mesh, tile_options);
      for (Face& f : tiles_only.face_origin) f = working.face_origin[f.index()];
    }
    seconds["tiles"] = seconds_since(t0);
  }
  const TiledMesh& tiled = segmented ? segmented->tiled : tiles_only;
  const bool refined = tiled.mesh.get() != input.get();
  std::vector<std::string> refined_because = tiled.refined_because;
  if (segmented) refined_because.insert(refined_because.end(), segmented->refined_because.begin(), segmented->refined_because.end());
  const SurfaceMesh& mesh = *tiled.mesh;
  const TilePartition& tiles = tiled.tiles;

  progress.stage("validate");
  t0 = std::chrono::steady_clock::now();
  const TileValidation validation = validate_tiles(mesh, tiles);
  seconds["validate"] = seconds_since(t0);

  // All quads when asked (EditRefused, a TopologyError, when the mesh has no room: exit 3).
  std::optional<QuadrangulateReport> quadrangulation;
  if (segmented && validation.valid() && args.quads) {
    progress.stage("quadrangulate");
    t0 = std::chrono::steady_clock::now();
    quadrangulation = quadrangulate(segmented->rough.layout, args.segmentation.quadrangulate_options());
    seconds["quadrangulate"] = seconds_since(t0);
  }

  // The layout (only from valid tiles: invalid ones are reported below).
  std::optional<LayoutResult> layout;
  if (segmented && validation.valid()) {
    progress.stage("check");
    layout = check_layout(std::move(segmented->rough), seconds);
  }
  const bool layout_valid = layout && layout->violations.empty();

  // The edit script, all or nothing (EditScriptError: exit 3, nothing written yet).
  EditScriptReport edited;
  if (layout_valid && script) {
    progress.stage("edits");
    t0 = std::chrono::steady_clock::now();
    EditScriptOptions edit_options;
    edit_options.segment = layout_options;
    PatchLayout& pl = layout->rough.layout;
    edited = apply_edit_script(pl, *script, edit_options);
    layout->cut = pl.cut();
    RoughLayoutReport& r = layout->rough.report;
    r.triangles = r.quads = 0;
    for (const Patch& p : pl.patches())
      if (p.alive) (p.is_triangle() ? r.triangles : r.quads) += 1;
    seconds["edits"] = seconds_since(t0);
  }

  // Outputs: the tiles always (they are valid, or the evidence of a bug); the layout files only
  // when the layout is valid.
  progress.stage("write");
  t0 = std::chrono::steady_clock::now();
  if (!args.tiles.empty()) {
    MeshAttributes attributes;
    std::vector<std::int32_t> ids(mesh.n_faces());
    attributes.face_colors.resize(mesh.n_faces());
    for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
      ids[f] = tiles.tile_of_face[f].value();
      attributes.face_colors[f] = tile_color(tiles.tile_of_face[f].index());
    }
    attributes.face_ints.emplace_back("tile", std::move(ids));
    write_mesh(args.tiles, to_soup(mesh, loaded.source), {}, attributes);
  }
  if (layout_valid) {
    const PatchLayout& pl = layout->rough.layout;
    if (!args.layout.empty()) save_layout(args.layout, pl);
    if (!args.colored.empty()) write_colored(args.colored, pl, *layout->cut, loaded.source);
    if (!args.curves.empty()) write_curves(args.curves, pl, *layout->cut);
  }
  seconds["write"] = seconds_since(t0);
  progress.done();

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
    j["mesh_hash"] = mesh_hash(mesh);  // of the same; a layout file records it
    j["working_split_edges"] = working_split_edges;  // long edges split to make the working mesh
    j["refinements"] = refined_because.size();
    j["refined_faces"] = tiled.refined_faces;
    j["refined_because"] = refined_because;
    j["user_corners"] = n_user;
    if (script) j["edits_applied"] = edited.applied;
    j["seed"] = args.segmentation.seed;
    j["disk_test"] = disk_test_name(args.segmentation.disk_test);
    j["tiles"] = tiles.n_tiles();
    j["corners"] = tiles.corners.size();
    j["corners_by_reason"] = reasons;
    j["sites"] = sites;
    j["rounds"] = tiles.rounds;
    // "valid" and "violations" cover every check that ran: the tiles, and the layout when built.
    nlohmann::json violations = nlohmann::json::array();
    for (const auto& v : validation.violations) violations.push_back({{"kind", v.kind}, {"message", v.message}});
    if (layout) {
      for (const auto& v : layout->violations) violations.push_back({{"kind", "layout"}, {"message", v}});
      const RoughLayoutReport& r = layout->rough.report;
      const PatchLayout& pl = layout->rough.layout;
      const auto [n_triangles, n_quads] = patch_counts(pl);
      j["patches"] = {{"triangles", n_triangles}, {"quads", n_quads}};
      if (quadrangulation) j["quadrangulate"] = quadrangulate_json(*quadrangulation);
      j["curves"] = pl.n_alive_curves();
      j["smooth"] = !args.segmentation.no_smooth;
      j["smoothed"] = r.smoothed;
      j["smoothing_fallbacks"] = r.smoothing_fallbacks;
      j["fallback_reasons"] = r.fallback_reasons;
      j["embedded_tiles"] = r.embedded_tiles;
      j["routed_whole"] = r.routed_by_search;
      if (layout->cut) j["cut_faces"] = layout->cut->mesh.n_faces();
      // The mesh the layout belongs to (load_layout checks it): the input or its working mesh
      // (which `fit --layout` and `edit` make again from INPUT), or after refinement passes the
      // refined mesh, which only --tiles writes.
      const bool loadable_from_input = refined_because.empty();
      j["layout_mesh"] = {{"refined", refined},
                          {"hash", mesh_hash(mesh)},
                          {"vertices", mesh.n_vertices()},
                          {"faces", mesh.n_faces()},
                          {"file", loadable_from_input  ? nlohmann::json(loaded.source)
                                   : args.tiles.empty() ? nlohmann::json(nullptr)
                                                        : nlohmann::json(args.tiles)}};
    }
    j["valid"] = validation.valid() && (!layout || layout_valid);
    j["violations"] = violations;
    j["problems"] = problems_json(loaded.build);
    j["seconds"] = seconds;
    j["peak_rss_bytes"] = peak_rss_bytes();
    write_json_file(args.report, j);
  }
  const bool summary = !args.progress.quiet;
  if (working_split_edges > 0 && summary)
    std::cout << "working mesh: " << working_split_edges << " long edges split\n";
  if (refined && summary)
    std::cout << "refined: " << refined_because.size() << " passes, " << mesh.n_faces() << " faces now (from " << input->n_faces()
              << ")\n";
  if (summary) {
    std::cout << "tiles: " << tiles.n_tiles() << " (" << tiles.rounds << " rounds; corners:";
    for (int r = 0; r < n_corner_reasons; ++r)
      if (by_reason[static_cast<std::size_t>(r)]) std::cout << " " << corner_reason_name(static_cast<CornerReason>(r)) << " " << by_reason[static_cast<std::size_t>(r)];
    std::cout << ")\n";
  }
  if (layout && summary) {
    const RoughLayoutReport& r = layout->rough.report;
    std::cout << "patches: " << r.triangles + r.quads << " (" << r.triangles << " triangles, " << r.quads << " quads), curves: "
              << r.curves << " (" << r.smoothed << " smoothed, " << r.smoothing_fallbacks << " kept their shortest path)\n";
    if (quadrangulation) {
      const QuadrangulateReport& q = *quadrangulation;
      std::cout << "quads: " << q.quads_after << " (" << q.pairs_merged << " triangle pairs merged, " << q.triangles_walked
                << " triangles joined and " << q.triangles_to_boundary << " walked to the boundary through " << q.quads_walked << " quads, " << q.triangles_split << " triangles split into three, " << q.doublet_corners << " corners inside two patches only" << (q.corners_kept_in_three ? "" : " (pairing as many triangles as possible: keeping corners in three patches split more)") << "; corner angles " << std::lround(q.after.angle_min) << ".." << std::lround(q.after.angle_max)
                << " degrees, median " << std::lround(q.after.angle_median) << "; side ratio median " << q.after.ratio_median << ", max "
                << q.after.ratio_max << "), curves: " << layout->rough.layout.n_alive_curves() << "\n";
    }
  }
  if (!validation.valid()) {
    std::cerr << "meshfit: error: internal: the tiles break their invariants:\n" << validation.summary();
    return 1;
  }
  if (layout && !layout_valid) {
    std::cerr << "meshfit: error: internal: the layout breaks its invariants (no layout file written):\n";
    for (const auto& v : layout->violations) std::cerr << "  " << v << "\n";
    return 1;
  }
  for (const std::string* path : {&args.tiles, &args.layout, &args.colored, &args.curves})
    if (!path->empty() && summary) std::cout << "written: " << *path << "\n";
  if (edited.applied > 0 && summary) std::cout << "edits: " << edited.applied << " applied from " << args.edits << "\n";
  for (const WholeSegmentation& w : edited.whole_segmentations)
    std::cerr << "meshfit: warning: edit " << w.index << " segmented the whole mesh again, replacing the edits before it: " << w.why << "\n";
  if (edited.mesh_changed)
    std::cerr << "meshfit: warning: the edits refined the mesh; the layout belongs to that mesh, which is not written\n";
  // A layout on the working mesh alone is loaded again against INPUT (load_layout_for); after
  // refinement passes it belongs to a mesh only --tiles writes.
  if (layout && !refined_because.empty()) {
    if (args.tiles.empty())
      std::cerr << "meshfit: warning: the mesh was refined, so the layout belongs to the refined mesh, which was not written:"
                   " add --tiles OUT.ply to be able to load the layout again\n";
    else if (summary)
      std::cout << "note: the mesh was refined; the layout belongs to the refined mesh in " << args.tiles << "\n";
  }
  return 0;
}

}  // namespace

Command add_segment_command(CLI::App& parent) {
  auto args = std::make_shared<SegmentArgs>();
  CLI::App* app = parent.add_subcommand(
      "segment", "Partition a mesh into disk-topology tiles and build the rough patch layout, their dual (paper 2.1-2.3)");
  app->footer(
      "The tiles PLY is the mesh that was partitioned. Where the tiles or the curves ran out of room the mesh is refined first\n"
      "(midpoint splits, same surface; the report says so in \"refinements\"), and then the tiles, the layout and\n"
      "the cut mesh all belong to the refined mesh: a layout file records that mesh's hash, so to load the layout\n"
      "again, also write --tiles and load the layout against that PLY. Without refinement the layout belongs to INPUT.\n"
      "With --tiles as the only output the layout is not built.");
  args->input.add_to(*app);
  args->segmentation.add_to(*app);
  args->progress.add_to(*app);
  app->add_option("--edits", args->edits,
                  "an edit script (meshfit-edits/1, docs/edit-scripts.md) applied to the layout before it is written;"
                  " an edit that fails stops the command (exit 3) with nothing written");
  app->add_flag("--quads", args->quads,
                "make every patch a quad (pair adjacent triangles, split the rest into three quads; paper 2.4); "
                "the report's \"quadrangulate\" says how, with the quads' corner angles and side ratios");
  CLI::Option_group* outputs = app->add_option_group("Outputs");
  outputs->add_option("-o,--layout", args->layout, "output JSON: the patch layout (meshfit-layout/1) of the partitioned mesh");
  outputs->add_option("--tiles", args->tiles,
                      "output PLY: the partitioned mesh (refined if it had to be) with a colour and an int 'tile' per face");
  outputs->add_option("--colored", args->colored,
                      "output PLY: the cut mesh (every curve a chain of edges) with a colour and an int 'patch' per face;"
                      " quads saturated, triangles pastel");
  outputs->add_option("--curves", args->curves, "output OBJ: every curve as a polyline 'curve_<id>' on the cut mesh");
  outputs->require_option(1, 0);
  app->add_option("--report", args->report, "write a JSON report");
  return {app, [args] { return run_segment(*args); }};
}

}  // namespace meshfit::cli
