#include "viewer/view_fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <tuple>

#include <unistd.h>

#include "meshfit/core/json_file.h"
#include "meshfit/core/text_file.h"
#include "meshfit/export/export_network.h"
#include "meshfit/layout/edit_transaction.h"
#include "meshfit/layout/quadrangulate.h"
#include "viewer/base64.h"
#include "viewer/view_json.h"

namespace meshfit::view {
namespace {

int count_option(const nlohmann::json& value, const char* key, int lo, int hi) {
  if (!value.is_number_integer() || value.get<long long>() < lo || value.get<long long>() > hi)
    throw MalformedOp(std::string("fit: \"") + key + "\" must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
  return value.get<int>();
}

double number_option(const nlohmann::json& value, const char* key, const char* what) {
  if (!value.is_number() || !std::isfinite(value.get<double>())) throw MalformedOp(std::string("fit: \"") + key + "\" must be " + what);
  return value.get<double>();
}

}  // namespace

ViewFitOptions fit_options_from_json(const nlohmann::json& j) {
  ViewFitOptions o;
  if (j.is_null()) return o;
  if (!j.is_object()) throw MalformedOp("fit: the options must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    if (key == "control_points") {
      o.control_points = count_option(value, "control_points", 4, 200);
    } else if (key == "max_control_points") {
      o.max_control_points = count_option(value, "max_control_points", 4, 200);
    } else if (key == "max_subdivisions") {
      o.max_subdivisions = count_option(value, "max_subdivisions", 0, 6);
    } else if (key == "tolerance") {
      if (value.is_null()) continue;
      o.tolerance = number_option(value, "tolerance", "null or a positive number (a fraction of the bounding-box diagonal)");
      if (!(*o.tolerance > 0)) throw MalformedOp("fit: \"tolerance\" must be null or a positive number (a fraction of the bounding-box diagonal)");
    } else if (key == "refine") {
      const std::string name = value.is_string() ? value.get<std::string>() : "";
      if (name != "uniform" && name != "strips") throw MalformedOp("fit: \"refine\" must be \"uniform\" or \"strips\"");
      o.refinement = name == "uniform" ? Refinement::uniform : Refinement::strips;
    } else if (key == "smoothing") {
      o.smoothing = number_option(value, "smoothing", "a number from 0 to 1e6");
      if (!(o.smoothing >= 0 && o.smoothing <= FitOptions::max_smoothing)) throw MalformedOp("fit: \"smoothing\" must be a number from 0 to 1e6");
    } else if (key == "fairness_rounds") {
      o.fairness_rounds = count_option(value, "fairness_rounds", 0, FitOptions::max_fairness_rounds);
    } else if (key == "corrections") {
      o.corrections = count_option(value, "corrections", 0, 1000);
    } else if (key == "relaxation") {
      o.relaxation = number_option(value, "relaxation", "a number from 1 to 2");
      if (!(o.relaxation >= 1 && o.relaxation <= 2)) throw MalformedOp("fit: \"relaxation\" must be a number from 1 to 2");
    } else if (key == "walk") {
      if (!value.is_boolean()) throw MalformedOp("fit: \"walk\" must be true or false");
      o.walk = value.get<bool>();
    } else if (key == "parametrization") {
      const auto method = value.is_string() ? parse_parametrization(value.get<std::string>()) : std::nullopt;
      if (!method) throw MalformedOp("fit: \"parametrization\" must be \"harmonic\", \"coons\" or \"auto\"");
      o.parametrization = *method;
    } else {
      throw MalformedOp("fit: unknown option " + json_quoted(key) +
                        " (known: control_points, tolerance, refine, max_control_points, max_subdivisions, parametrization, smoothing, fairness_rounds, corrections, "
                        "relaxation, walk)");
    }
  }
  if (o.tolerance && o.max_control_points < o.control_points)
    throw MalformedOp("fit: \"max_control_points\" is below \"control_points\"");
  return o;
}

FitLayoutOptions layout_fit_options(const ViewFitOptions& options) {
  FitLayoutOptions o;
  o.fit.control_points = options.control_points;
  o.fit.tolerance = options.tolerance;
  o.fit.refinement = options.refinement;
  o.fit.max_control_points = options.max_control_points;
  o.fit.parametrization = options.parametrization;
  o.fit.smoothing = options.smoothing;
  o.fit.fairness_rounds = options.fairness_rounds;
  o.fit.max_corrections = options.corrections;
  o.fit.relaxation = options.relaxation;
  o.quadrangulate.walk_triangles = options.walk;
  o.max_subdivisions = options.max_subdivisions;
  return o;
}

std::shared_ptr<const ViewFit> fit_view(std::shared_ptr<const ViewState> state, const ViewFitOptions& options, const ViewFit* previous,
                                        const FitMonitor& monitor) {
  auto fit = std::make_shared<ViewFit>();
  FitLayoutOptions o = layout_fit_options(options);
  o.stage = monitor.stage;
  o.fit.progress = monitor.progress;
  o.fit.cancel = monitor.cancel;
  static_cast<LayoutFit&>(*fit) = fit_layout(state->layout, o, previous);
  fit->state = std::move(state);
  fit->view_options = options;
  return fit;
}

namespace {

// The model of estimate_fit_memory, fitted to the peak resident memory of `meshfit fit
// --corrections 0` on cow and armadillo (docs/view.md, "Memory"): bytes per unknown times log2 of
// the unknowns, plus bytes per mesh face.
constexpr double bytes_per_unknown_log = 240.0;
constexpr double bytes_per_face = 400.0;
constexpr double fixed_bytes = 20e6;

double model_bytes(double quads, int n, std::size_t faces) {
  const double unknowns = std::max(1.0, quads * n * n);
  return fixed_bytes + bytes_per_face * static_cast<double>(faces) + bytes_per_unknown_log * unknowns * std::log2(std::max(2.0, unknowns));
}

}  // namespace

FitMemoryEstimate estimate_fit_memory(std::size_t quads, std::size_t faces, const ViewFitOptions& options) {
  FitMemoryEstimate e;
  e.patches = quads;
  e.control_points = options.control_points;
  if (options.tolerance) {
    for (int s = 0; s < options.max_subdivisions; ++s) e.patches *= 4;
    e.control_points = std::max(options.control_points, options.max_control_points);
  }
  e.bytes = static_cast<std::size_t>(model_bytes(static_cast<double>(e.patches), e.control_points, faces));
  return e;
}

int largest_control_points(std::size_t quads, std::size_t faces, int subdivisions, std::size_t budget) {
  double patches = static_cast<double>(quads);
  for (int s = 0; s < subdivisions; ++s) patches *= 4;
  int n = 3;
  while (n < 200 && model_bytes(patches, n + 1, faces) <= static_cast<double>(budget)) ++n;
  return n;
}

std::size_t quad_patch_count(const PatchLayout& layout, const ViewFitOptions& options) {
  PatchLayout copy = layout;
  try {
    quadrangulate(copy, layout_fit_options(options).quadrangulate);
  } catch (const EditRefused&) {
    return layout.n_alive_patches();
  }
  return copy.n_alive_patches();
}

std::size_t default_memory_budget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::size_t{4} << 30;  // unknown: a conservative 4 GiB
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) / 2;
}

std::string format_bytes(std::size_t bytes) {
  char text[32];
  const double b = static_cast<double>(bytes);
  if (b >= 1e9)
    std::snprintf(text, sizeof text, "%.1f GB", b / 1e9);
  else
    std::snprintf(text, sizeof text, "%.0f MB", b / 1e6);
  return text;
}

nlohmann::json fit_options_json(const ViewFitOptions& o) {
  return {{"control_points", o.control_points},
          {"tolerance", o.tolerance ? nlohmann::json(*o.tolerance) : nlohmann::json(nullptr)},
          {"refine", refinement_name(o.refinement)},
          {"max_control_points", o.max_control_points},
          {"max_subdivisions", o.max_subdivisions},
          {"parametrization", parametrization_name(o.parametrization)},
          {"smoothing", o.smoothing},
          {"fairness_rounds", o.fairness_rounds},
          {"corrections", o.corrections},
          {"relaxation", o.relaxation},
          {"walk", o.walk}};
}

nlohmann::json fit_summary_json(const ViewFit& fit, bool stale) {
  const FitReport& r = fit.result.report;
  const double diagonal = r.diagonal;
  const auto relative = [&](double d) { return diagonal > 0 ? d / diagonal : 0.0; };
  nlohmann::json per_patch = nlohmann::json::array();
  for (std::size_t p = 0; p < r.patches.size(); ++p) {
    const PatchFitReport& q = r.patches[p];
    per_patch.push_back({{"id", p},
                         {"origin", fit.patch_origin[p].value()},
                         {"points", q.n_points},
                         {"max", q.max_distance},
                         {"rms", q.rms_distance},
                         {"surface_to_mesh_max", p < fit.surface_to_mesh.patch_max.size() ? fit.surface_to_mesh.patch_max[p] : 0.0},
                         {"flipped_faces", q.flipped_faces}});
  }
  const ViewFitOptions& o = fit.view_options;
  return {{"stale", stale},
          {"control_points", r.control_points},
          {"degree", r.degree},
          {"corrections", r.corrections},
          {"relaxation_retries", r.relaxation_retries},
          {"fairness", {{"rounds", r.fairness.rounds}, {"kept", r.fairness.kept}, {"raised_patches", r.fairness.raised_patches}}},
          {"parametrization", parametrization_name(r.parametrization)},
          {"tolerance", r.tolerance ? nlohmann::json(*r.tolerance) : nlohmann::json(nullptr)},
          {"tolerance_met", r.tolerance_met},
          {"patches", fit.input.n_patches()},
          {"subdivisions", fit.subdivisions},
          {"refitted", fit.refitted},
          {"seconds", fit.wall.total},
          {"step_seconds",
           {{"quadrangulate", fit.wall.quadrangulate},
            {"subdivide", fit.wall.subdivide},
            {"cut", fit.wall.cut},
            {"fit", fit.wall.fit},
            {"deviation", fit.wall.deviation}}},
          {"diagonal", diagonal},
          {"deviation",
           {{"vertices", fit.deviation_vertices},
            {"max", fit.deviation.max},
            {"rms", fit.deviation.rms},
            {"max_relative", relative(fit.deviation.max)},
            {"rms_relative", relative(fit.deviation.rms)}}},
          {"surface_to_mesh",
           {{"samples", fit.surface_to_mesh.samples},
            {"max", fit.surface_to_mesh.max},
            {"rms", fit.surface_to_mesh.rms},
            {"max_relative", relative(fit.surface_to_mesh.max)},
            {"rms_relative", relative(fit.surface_to_mesh.rms)},
            {"worst_patch", fit.surface_to_mesh.worst_patch}}},
          {"c0_gap", r.c0_gap},
          {"quadrangulation",
           {{"pairs_merged", fit.quadrangulation.pairs_merged},
            {"triangles_walked", fit.quadrangulation.triangles_walked},
            {"triangles_to_boundary", fit.quadrangulation.triangles_to_boundary},
            {"triangles_split", fit.quadrangulation.triangles_split},
            {"doublet_corners", fit.quadrangulation.doublet_corners},
            {"corners_kept_in_three", fit.quadrangulation.corners_kept_in_three}}},
          {"options", fit_options_json(o)},
          {"per_patch", per_patch}};
}

nlohmann::json fit_surface_json(const ViewFit& fit) {
  std::vector<Vec3> positions(fit.closest.size());
  std::vector<double> deviation(fit.closest.size());
  double largest = 0;
  for (std::size_t v = 0; v < fit.closest.size(); ++v) {
    positions[v] = fit.closest[v].closest.point;
    deviation[v] = fit.closest[v].closest.distance;
    largest = std::max(largest, deviation[v]);
  }
  std::vector<std::int32_t> face_patch(fit.input.face_patch.size());
  for (std::size_t f = 0; f < face_patch.size(); ++f) face_patch[f] = fit.input.face_patch[f].value();
  const FitReport& r = fit.result.report;
  return {{"vertices", positions.size()},
          {"faces", fit.cut.mesh.n_faces()},
          {"positions", positions_b64(positions)},
          {"triangles", triangles_b64(fit.cut.mesh)},
          {"deviation", base64_float32(deviation)},
          {"face_patch", base64_int32(face_patch)},
          {"scale", r.tolerance ? *r.tolerance : largest}};
}

std::string fit_cad_bytes(const ViewFit& fit, const std::string& extension, const std::string& product_name) {
  // A private folder of our own (mkdtemp: mode 0700, a fresh name), never a path from a request.
  std::string pattern = (std::filesystem::temp_directory_path() / "meshfit-view-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw IoError("cannot make a temporary folder for the " + extension + " file: " + std::strerror(errno));
  const std::filesystem::path dir = pattern;
  struct Remove {
    std::filesystem::path dir;
    ~Remove() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  } remove{dir};
  const std::filesystem::path file = dir / ("fit." + extension);
  ExportOptions options;
  options.cad.product_name = product_name;
  export_network({file}, fit.result.network, fit.input.patch_sides, options);
  return read_text_file(file, "the exported file");
}

}  // namespace meshfit::view
