#include "viewer/view_fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <tuple>

#include "meshfit/core/text_file.h"
#include "meshfit/export/export_network.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/layout/quadrangulate.h"
#include "viewer/base64.h"
#include "viewer/view_json.h"
#include "viewer/view_refit.h"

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

double seconds_since(std::chrono::steady_clock::time_point& t) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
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
    } else if (key == "tolerance") {
      if (value.is_null()) continue;
      o.tolerance = number_option(value, "tolerance", "null or a positive number (a fraction of the bounding-box diagonal)");
      if (!(*o.tolerance > 0)) throw MalformedOp("fit: \"tolerance\" must be null or a positive number (a fraction of the bounding-box diagonal)");
    } else if (key == "smoothing") {
      o.smoothing = number_option(value, "smoothing", "a number >= 0");
      if (o.smoothing < 0) throw MalformedOp("fit: \"smoothing\" must be a number >= 0");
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
      throw MalformedOp("fit: unknown option \"" + key +
                        "\" (known: control_points, tolerance, max_control_points, parametrization, smoothing, corrections, relaxation, walk)");
    }
  }
  if (o.tolerance && o.max_control_points < o.control_points)
    throw MalformedOp("fit: \"max_control_points\" is below \"control_points\"");
  return o;
}

std::vector<Vec3> curve_positions(const PatchLayout& layout, CurveId curve) {
  std::vector<Vec3> points;
  for (const SurfacePoint& sp : layout.curve(curve).path) points.push_back(sp.position(layout.base()));
  const auto less = [](const Vec3& a, const Vec3& b) { return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z()); };
  if (std::lexicographical_compare(points.rbegin(), points.rend(), points.begin(), points.end(), less)) std::reverse(points.begin(), points.end());
  return points;
}

std::shared_ptr<const ViewFit> fit_view(std::shared_ptr<const ViewState> state, const ViewFitOptions& options, const ViewFit* previous) {
  const auto t0 = std::chrono::steady_clock::now();
  auto t = t0;
  auto fit = std::make_shared<ViewFit>();
  fit->state = std::move(state);
  fit->options = options;

  // 1. All quads, on a copy: the session's layout keeps its triangles. Triangles are paired as in
  // the previous fit where its pairs are still there (same curve between them, bitwise).
  fit->quads = fit->state->layout;
  QuadrangulateOptions quad_options;
  quad_options.walk_triangles = options.walk;
  if (previous && !previous->merged_paths.empty() && previous->quads.base_ptr() == fit->quads.base_ptr())
    quad_options.prefer_merge_across = [&](const PatchLayout& l, CurveId k) {
      return std::find(previous->merged_paths.begin(), previous->merged_paths.end(), curve_positions(l, k)) != previous->merged_paths.end();
    };
  fit->quadrangulation = quadrangulate(fit->quads, quad_options);
  for (const CurveId k : fit->quadrangulation.merged_across) fit->merged_paths.push_back(curve_positions(fit->state->layout, k));
  fit->quads_text = layout_to_text(fit->quads);
  fit->step_seconds.quadrangulate = seconds_since(t);
  if (previous && previous->options == options && previous->quads.base_ptr() == fit->quads.base_ptr() &&
      previous->quads_text == fit->quads_text) {
    auto reused = std::make_shared<ViewFit>(*previous);
    reused->state = fit->state;
    reused->refitted = 0;
    reused->step_seconds = {};
    reused->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return reused;
  }

  // 2. Cut and fit (paper §3), as `meshfit fit` does.
  fit->cut = fit->quads.cut();
  fit->input = fit_input_from_layout(fit->quads, fit->cut, &fit->patch_origin);
  fit->step_seconds.cut = seconds_since(t);
  FitOptions fit_options;
  fit_options.control_points = options.control_points;
  fit_options.tolerance = options.tolerance;
  fit_options.max_control_points = std::max(options.max_control_points, options.control_points);
  fit_options.parametrization = options.parametrization;
  fit_options.smoothing = options.smoothing;
  fit_options.max_corrections = options.corrections;
  fit_options.relaxation = options.relaxation;
  // Only the changed patches, when there is a fit of the same options on the same mesh to keep the
  // others from (view_refit.h); else, or when that is not worth it, every patch.
  std::optional<PartialRefit> partial;
  if (previous && previous->options == options && previous->quads.base_ptr() == fit->quads.base_ptr())
    partial = refit_changed_patches(*previous, fit->cut.mesh, fit->input, fit_options);
  if (partial) {
    fit->result = std::move(partial->result);
    fit->closest = std::move(partial->closest);
    fit->refitted = partial->refitted;
    fit->step_seconds.fit = partial->fit_seconds;
    fit->step_seconds.deviation = partial->deviation_seconds;
    seconds_since(t);
  } else {
    fit->result = fit_patches(fit->cut.mesh, fit->input, fit_options);
    fit->refitted = fit->input.n_patches();
    fit->step_seconds.fit = seconds_since(t);

    // 3. Where each vertex lands on the surfaces; the deviation of the state's mesh vertices.
    fit->closest = vertex_closest_points(fit->cut.mesh, fit->input, fit->result.network);
    fit->step_seconds.deviation = seconds_since(t);
  }
  const std::size_t n = std::min(fit->state->mesh->n_vertices(), fit->closest.size());
  double sum = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const double d = fit->closest[v].closest.distance;
    fit->max_deviation = std::max(fit->max_deviation, d);
    sum += d * d;
  }
  fit->rms_deviation = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  fit->diagonal = fit->result.report.diagonal;
  fit->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return fit;
}

nlohmann::json fit_summary_json(const ViewFit& fit, bool stale) {
  const FitReport& r = fit.result.report;
  const auto relative = [&](double d) { return fit.diagonal > 0 ? d / fit.diagonal : 0.0; };
  nlohmann::json per_patch = nlohmann::json::array();
  for (std::size_t p = 0; p < r.patches.size(); ++p) {
    const PatchFitReport& q = r.patches[p];
    per_patch.push_back({{"id", p},
                         {"origin", fit.patch_origin[p].value()},
                         {"points", q.n_points},
                         {"max", q.max_distance},
                         {"rms", q.rms_distance},
                         {"flipped_faces", q.flipped_faces}});
  }
  const ViewFitOptions& o = fit.options;
  return {{"stale", stale},
          {"control_points", r.control_points},
          {"degree", r.degree},
          {"corrections", r.corrections},
          {"relaxation_retries", r.relaxation_retries},
          {"parametrization", parametrization_name(r.parametrization)},
          {"tolerance", r.tolerance ? nlohmann::json(*r.tolerance) : nlohmann::json(nullptr)},
          {"tolerance_met", r.tolerance_met},
          {"patches", fit.input.n_patches()},
          {"refitted", fit.refitted},
          {"seconds", fit.seconds},
          {"step_seconds",
           {{"quadrangulate", fit.step_seconds.quadrangulate},
            {"cut", fit.step_seconds.cut},
            {"fit", fit.step_seconds.fit},
            {"deviation", fit.step_seconds.deviation}}},
          {"diagonal", fit.diagonal},
          {"deviation",
           {{"vertices", std::min(fit.state->mesh->n_vertices(), fit.closest.size())},
            {"max", fit.max_deviation},
            {"rms", fit.rms_deviation},
            {"max_relative", relative(fit.max_deviation)},
            {"rms_relative", relative(fit.rms_deviation)}}},
          {"c0_gap", r.c0_gap},
          {"quadrangulation",
           {{"pairs_merged", fit.quadrangulation.pairs_merged},
            {"triangles_walked", fit.quadrangulation.triangles_walked},
            {"triangles_to_boundary", fit.quadrangulation.triangles_to_boundary},
            {"triangles_split", fit.quadrangulation.triangles_split}}},
          {"options",
           {{"control_points", o.control_points},
            {"tolerance", o.tolerance ? nlohmann::json(*o.tolerance) : nlohmann::json(nullptr)},
            {"max_control_points", o.max_control_points},
            {"parametrization", parametrization_name(o.parametrization)},
            {"smoothing", o.smoothing},
            {"corrections", o.corrections},
            {"relaxation", o.relaxation},
            {"walk", o.walk}}},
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
