#include "viewer/view_api.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <functional>
#include <iostream>

#include "meshfit/core/json_file.h"
#include "meshfit/layout/edit_transaction.h"
#include "meshfit/layout/layout_json.h"
#include "viewer/array_bundle.h"
#include "viewer/view_fit.h"
#include "viewer/view_json.h"
#include "viewer/view_ops.h"

namespace meshfit::view {
namespace {

constexpr const char* json_type = "application/json; charset=utf-8";

// Strings a response carries (a file name as title, a message quoting a request) may hold bytes that
// are not UTF-8: they are sent as U+FFFD rather than failing the answer.
ApiResponse json_response(const nlohmann::json& j, int status = 200) {
  return {status, json_type, j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), {}};
}

ApiResponse download(std::string body, const std::string& file_name) {
  return {200, json_type, std::move(body), {{"Content-Disposition", "attachment; filename=\"" + file_name + "\""}}};
}

//! "/api/patches/12" -> 12; anything else after the prefix (sign, letters, nothing) -> -1.
long parse_id(std::string_view text) {
  long id = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty() || text.front() == '-') return -1;
  return id;
}

bool is_json_content(const std::string& content_type) {
  const std::string_view t = std::string_view(content_type).substr(0, content_type.find(';'));
  return t == "application/json";
}

//! The request body as JSON (null when empty).
//! \throw MalformedOp for a body that is not UTF-8, not JSON, or holds a number beyond a double's range.
nlohmann::json parse_body(const std::string& body) {
  if (body.empty()) return nullptr;
  if (const auto bad = invalid_utf8_offset(body))
    throw MalformedOp("the request body is not valid UTF-8: byte " + std::to_string(static_cast<unsigned char>(body[*bad])) +
                      " at offset " + std::to_string(*bad));
  try {
    return parse_json_text(body, "the request body");
  } catch (const InvalidInputError& e) {
    throw MalformedOp(std::string("malformed JSON: ") + e.what());
  }
}

}  // namespace

ApiResponse error_response(int status, const std::string& message) {
  return json_response({{"error", message}, {"status", status}}, status);
}

ApiResponse refused_response(const EditRefused& e) {
  nlohmann::json j = {{"error", e.what()}, {"status", 422}};
  if (const auto& p = e.place()) j["at"] = {p->x(), p->y(), p->z()};
  return json_response(j, 422);
}

std::optional<std::size_t> invalid_utf8_offset(std::string_view text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = byte(i);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte (RFC 3629 table)
    if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + n >= text.size()) return i;  // the sequence is cut off by the end
    if (byte(i + 1) < lo || byte(i + 1) > hi) return i;
    for (std::size_t k = 2; k <= n; ++k)
      if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return i;
    i += n + 1;
  }
  return std::nullopt;
}

void ViewApi::log(const std::string& line) const {
  if (options_.log) {
    options_.log(line);
  } else {
    std::cerr << line << std::endl;
  }
}

ViewApi::ViewApi(ViewSession session, WebAssets assets, ApiOptions options)
    : session_(std::move(session)),
      assets_(std::move(assets)),
      options_(std::move(options)) {
  memory_budget_ = options_.memory_budget ? options_.memory_budget : default_memory_budget();
}

ViewApi::~ViewApi() = default;  // job_'s destructor cancels the fit and joins its thread

bool ViewApi::cancel_fit() {
  std::lock_guard lock(mutex_);
  if (!job_ || job_->finished()) return false;
  job_->cancel();
  return true;
}

void ViewApi::collect_fit() {
  if (!job_ || !job_->finished()) return;
  FitJob::Outcome outcome = job_->take();
  last_job_ = job_->progress_json();
  job_.reset();
  if (outcome.fit) fit_ = std::move(outcome.fit);
}

nlohmann::json ViewApi::fit_progress() const {
  if (job_) return job_->progress_json();
  return last_job_.is_null() ? nlohmann::json{{"state", "idle"}} : last_job_;
}

std::size_t ViewApi::quad_patches(const ViewFitOptions& options) {
  const std::shared_ptr<const ViewState>& state = session_.current_ptr();
  // States that left the history (and whose address a new one may take) are forgotten first.
  std::erase_if(quad_counts_, [](const QuadCount& c) { return c.state.expired(); });
  for (const QuadCount& c : quad_counts_)
    if (c.state.lock() == state && c.walk == options.walk) return c.quads;
  quad_counts_.push_back({state, options.walk, quad_patch_count(state->layout, options)});
  return quad_counts_.back().quads;
}

nlohmann::json ViewApi::fit_limits() {
  const ViewFitOptions defaults;
  const std::size_t quads = quad_patches(defaults);
  return {{"memory_budget", memory_budget_},
          {"quads", quads},
          {"largest_control_points", largest_control_points(quads, session_.current().mesh->n_faces(), 0, memory_budget_)}};
}

void ViewApi::set_allowed_hosts(std::vector<std::string> hosts) {
  std::lock_guard lock(mutex_);
  options_.allowed_hosts = std::move(hosts);
}

ApiResponse ViewApi::handle(const ApiRequest& request) {
  std::lock_guard lock(mutex_);
  collect_fit();
  ApiResponse response;
  if (!options_.allowed_hosts.empty() && !request.host.empty() &&
      std::find(options_.allowed_hosts.begin(), options_.allowed_hosts.end(), request.host) == options_.allowed_hosts.end())
    response = error_response(403, "host \"" + request.host + "\" is not this server");
  else if (request.body.size() > options_.max_body)
    response = error_response(413, "request body of " + std::to_string(request.body.size()) + " bytes is larger than the limit of " +
                                       std::to_string(options_.max_body));
  else {
    try {
      response = route(request);
    } catch (const std::exception& e) {
      // Not the request's fault: every refusal of a request is caught in route.
      log("meshfit view: internal error answering " + request.method + " " + request.path + ": " + e.what());
      response = error_response(500, std::string("internal error: ") + e.what());
    }
  }
  response.headers.emplace_back("Cache-Control", "no-store");
  response.headers.emplace_back("X-Content-Type-Options", "nosniff");
  return response;
}

nlohmann::json ViewApi::summary(bool with_limits) {
  const ViewState& state = session_.current();
  std::size_t triangles = 0, quads = 0;
  for (const Patch& p : state.layout.patches())
    if (p.alive) (p.is_triangle() ? triangles : quads) += 1;
  nlohmann::json operations = nlohmann::json::array();
  for (const auto& [name, op] : view_operations()) operations.push_back(name);
  return {{"title", options_.title},
          {"revision", session_.revision()},
          {"mesh",
           {{"hash", state.mesh_hash},
            {"vertices", state.mesh->n_vertices()},
            {"faces", state.mesh->n_faces()},
            {"refined", state.mesh != session_.input_ptr()},
            {"refined_because", state.refined_because}}},
          {"history",
           {{"position", session_.history_position()},
            {"size", session_.history_size()},
            {"can_undo", session_.can_undo()},
            {"can_redo", session_.can_redo()}}},
          {"edits", state.ops.size()},
          {"operations", operations},
          {"user_corners", state.layout.user_corners.size()},
          {"fit", fit_ ? nlohmann::json({{"stale", fit_stale()}, {"patches", fit_->input.n_patches()}}) : nlohmann::json(nullptr)},
          {"fit_job", fit_progress()},
          {"fit_limits", with_limits ? fit_limits() : nlohmann::json(nullptr)},
          {"tiles", state.tiles ? nlohmann::json(state.tiles->n_tiles()) : nlohmann::json(nullptr)},
          {"tiles_hash", state.tiles ? nlohmann::json(tiles_hash(state)) : nlohmann::json(nullptr)},
          {"layout",
           {{"corners", state.layout.n_alive_corners()},
            {"curves", state.layout.n_alive_curves()},
            {"patches", {{"triangles", triangles}, {"quads", quads}}}}}};
}

bool ViewApi::fit_stale() const { return fit_ && fit_->state != session_.current_ptr(); }

ApiResponse ViewApi::route(const ApiRequest& request) {
  using Handler = std::function<ApiResponse()>;
  const std::string& path = request.path;
  const ViewState& state = session_.current();

  // The page.
  if (const WebAsset* asset = assets_.find(path)) {
    if (request.method != "GET") return error_response(405, request.method + " " + path + ": only GET");
    return {200, asset->content_type, asset->body, {}};
  }

  // One patch by id.
  constexpr std::string_view patches_prefix = "/api/patches/";
  if (path.starts_with(patches_prefix)) {
    if (request.method != "GET") return error_response(405, request.method + " " + path + ": only GET");
    const long id = parse_id(std::string_view(path).substr(patches_prefix.size()));
    if (id < 0) return error_response(404, "no patch \"" + path.substr(patches_prefix.size()) + "\": ids are numbers");
    if (static_cast<std::size_t>(id) >= state.layout.patches().size() || !state.layout.patches()[static_cast<std::size_t>(id)].alive)
      return error_response(404, "no patch " + std::to_string(id) + " in the layout (" + std::to_string(state.layout.n_alive_patches()) +
                                     " live patches, ids below " + std::to_string(state.layout.patches().size()) + ")");
    return json_response(patch_json(state, PatchId(static_cast<std::size_t>(id))));
  }

  // Where a corner may be moved to.
  constexpr std::string_view corners_prefix = "/api/corners/";
  constexpr std::string_view region_suffix = "/region";
  if (path.starts_with(corners_prefix) && path.ends_with(region_suffix) && path.size() > corners_prefix.size() + region_suffix.size()) {
    if (request.method != "GET") return error_response(405, request.method + " " + path + ": only GET");
    const std::string text = path.substr(corners_prefix.size(), path.size() - corners_prefix.size() - region_suffix.size());
    const long id = parse_id(text);
    if (id < 0) return error_response(404, "no corner \"" + text + "\": ids are numbers");
    if (static_cast<std::size_t>(id) >= state.layout.corners().size() || !state.layout.corners()[static_cast<std::size_t>(id)].alive)
      return error_response(404, "no corner " + std::to_string(id) + " in the layout (" + std::to_string(state.layout.n_alive_corners()) +
                                     " live corners, ids below " + std::to_string(state.layout.corners().size()) + ")");
    try {
      return json_response(corner_region_json(state, CornerId(static_cast<std::size_t>(id))));
    } catch (const EditRefused& e) {
      return refused_response(e);
    }
  }

  // The fit.
  const auto no_fit = [] { return error_response(404, "no fit yet: POST /api/fit fits the layout"); };
  const auto cad_download = [&](const std::string& extension, const std::string& type) -> ApiResponse {
    if (!fit_) return no_fit();
    if (fit_stale()) return error_response(409, "the layout changed since the last fit: fit again before downloading " + extension);
    try {
      std::string bytes = fit_cad_bytes(*fit_, extension, std::filesystem::path(options_.title).stem().string());
      return {200, type, std::move(bytes), {{"Content-Disposition", "attachment; filename=\"fit." + extension + "\""}}};
    } catch (const TopologyError& e) {
      return error_response(422, e.what());
    } catch (const IoError& e) {
      log("meshfit view: internal error answering " + request.method + " " + path + ": " + e.what());
      return error_response(500, e.what());
    }
  };

  // The state.
  const std::vector<std::pair<std::string, Handler>> gets{
      {"/api/session", [&] { return json_response(summary()); }},
      {"/api/mesh", [&] { return json_response(mesh_json(*state.mesh, state.mesh_hash)); }},
      {"/api/tiles",
       [&] {
         if (!state.tiles)
           return error_response(404, "no tiles: the layout was loaded from a file; tiles exist once an edit segments the whole mesh again");
         return json_response(tiles_json(state));
       }},
      {"/api/layout", [&] { return ApiResponse{200, array_bundle_content_type, layout_view_bundle(state), {}}; }},
      {"/api/layout.json", [&] { return download(layout_to_text(state.layout), "layout.json"); }},
      {"/api/edits.json", [&] { return download(session_.edit_script().dump(2) + "\n", "edits.json"); }},
      {"/api/fit", [&] { return fit_ ? json_response(fit_summary_json(*fit_, fit_stale())) : no_fit(); }},
      {"/api/fit/progress", [&] { return json_response(fit_progress()); }},
      {"/api/fit/limits", [&] { return json_response(fit_limits()); }},
      {"/api/fit/surface", [&] { return fit_ ? json_response(fit_surface_json(*fit_)) : no_fit(); }},
      {"/api/fit.step", [&] { return cad_download("step", "model/step"); }},
      {"/api/fit.iges", [&] { return cad_download("iges", "model/iges"); }},
  };

  // Changes: the body is JSON; refusals leave the session as it was.
  const auto guarded = [&](const std::function<ApiResponse(const nlohmann::json&)>& act) -> ApiResponse {
    try {
      return act(parse_body(request.body));
    } catch (const MalformedOp& e) {
      return error_response(400, e.what());
    } catch (const InvalidInputError& e) {
      return error_response(422, e.what());
    } catch (const EditRefused& e) {
      return refused_response(e);
    } catch (const TopologyError& e) {
      return error_response(422, e.what());
    } catch (const SolverError& e) {
      return error_response(422, e.what());
    } catch (const IoError& e) {
      return error_response(422, e.what());
    }
  };
  const auto fit_running = [] { return error_response(409, "a fit is running: edits, undo and redo wait until it ends or is cancelled"); };
  const auto change = [&](const std::function<void(const nlohmann::json&)>& act) {
    if (job_) return fit_running();
    return guarded([&](const nlohmann::json& body) {
      act(body);
      return json_response(summary(false));
    });
  };
  const std::vector<std::pair<std::string, Handler>> posts{
      {"/api/edit",
       [&] {
         if (job_) return fit_running();
         return guarded([&](const nlohmann::json& op) {
           session_.apply(op);
           nlohmann::json answer = summary(false);
           answer["applied"] = session_.current().applied;
           return json_response(answer);
         });
       }},
      {"/api/undo",
       [&] {
         if (job_) return fit_running();
         if (!session_.can_undo()) return error_response(409, "undo: nothing to undo");
         return change([&](const nlohmann::json&) { session_.undo(); });
       }},
      {"/api/redo",
       [&] {
         if (job_) return fit_running();
         if (!session_.can_redo()) return error_response(409, "redo: nothing to redo");
         return change([&](const nlohmann::json&) { session_.redo(); });
       }},
      {"/api/fit",
       [&] {
         return guarded([&](const nlohmann::json& body) {
           const ViewFitOptions options = fit_options_from_json(body);
           if (job_) {
             const nlohmann::json p = job_->progress_json();
             return error_response(409, "a fit is running (" + p["stage"].get<std::string>() + ", " +
                                            std::to_string(static_cast<int>(100 * p["fraction"].get<double>())) + " %): wait for it or cancel it");
           }
           const std::size_t quads = quad_patches(options);
           const std::size_t faces = session_.current().mesh->n_faces();
           const FitMemoryEstimate estimate = estimate_fit_memory(quads, faces, options);
           if (estimate.bytes > memory_budget_) {
             const int n = largest_control_points(quads, faces, options.tolerance ? options.max_subdivisions : 0, memory_budget_);
             std::string advice = n >= 4 ? "use at most " + std::to_string(n) + " control points per side"
                                         : "no control-point count fits; the mesh is too large for the budget";
             if (options.tolerance) advice += (n >= 4 ? " as max_control_points" : "") + std::string(", or fewer subdivisions");
             return error_response(422, "this fit would need about " + format_bytes(estimate.bytes) + " of memory (" +
                                            std::to_string(estimate.patches) + " patches of " + std::to_string(estimate.control_points) + " x " +
                                            std::to_string(estimate.control_points) + " control points) but the budget is " +
                                            format_bytes(memory_budget_) + ": " + advice);
           }
           job_ = std::make_unique<FitJob>(session_.current_ptr(), options, fit_, estimate);
           return json_response(job_->progress_json(), 202);
         });
       }},
      {"/api/fit/cancel",
       [&] {
         if (!job_) return error_response(409, "no fit is running");
         job_->cancel();
         return json_response(job_->progress_json());
       }},
  };

  const auto find = [&](const std::vector<std::pair<std::string, Handler>>& table) -> const Handler* {
    for (const auto& [route_path, handler] : table)
      if (route_path == path) return &handler;
    return nullptr;
  };
  const Handler* get = find(gets);
  const Handler* post = find(posts);
  if (request.method == "GET" && get) return (*get)();
  if (request.method == "POST" && post) {
    if (!is_json_content(request.content_type))
      return error_response(415, "POST " + path + " needs Content-Type: application/json (got \"" + request.content_type + "\")");
    return (*post)();
  }
  if (get || post)
    return error_response(405, request.method + " " + path + ": only " + (get && post ? "GET and POST" : get ? "GET" : "POST"));
  return error_response(404, "no route " + request.method + " " + path);
}

}  // namespace meshfit::view
