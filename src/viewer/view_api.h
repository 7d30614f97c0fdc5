#pragma once
//! \file
//! The viewer's HTTP API without sockets: a request (method, path, body) in, a response out.
//! ViewServer feeds it from cpp-httplib; tests call `handle` directly.
//!
//! Routes (JSON unless said otherwise; errors are `{"error": message, "status": code}`):
//! | route | what |
//! |---|---|
//! | GET /, /main.js, ... | the page (WebAssets: a fixed list) |
//! | GET /api/session | revision, mesh hash and size, tiles hash, history, counts, known operations, fit limits |
//! | GET /api/mesh | the layout's mesh: positions (base64 float32, 3 per vertex), triangles (base64 uint32, 3 per face), which sides of its faces show (mesh_facing) |
//! | GET /api/tiles | per face of that mesh its tile (base64 int32) and a colour per tile, their hash; 404 without tiles |
//! | GET /api/layout | an array bundle (array_bundle.h, layout_view_bundle): corners, user corners, curves and their points, patches (kind, sides, area, colour), the cut mesh (the vertices it adds to the mesh, its triangles) and its face_patch |
//! | GET /api/patches/ID | one patch's information; 404 for an unknown or removed id |
//! | GET /api/corners/ID/region | where corner ID may be moved to (corner_region_json); 404 for an unknown or removed id |
//! | POST /api/edit | body: one edit-script operation; 200 with the session summary (its "fit_limits" null) and "applied" (how it applied: view_ops.h, or null), 400 malformed, 422 refused (state unchanged; "at": [x, y, z] when the reason names a place) |
//! | POST /api/undo, /api/redo | 200 with the session summary (its "fit_limits" null); 409 when there is nothing to undo / redo |
//! | GET /api/layout.json | download: the layout (meshfit-layout/1) |
//! | GET /api/edits.json | download: the edit script of the session so far (meshfit-edits/1) |
//! | POST /api/fit | body: fit options (view_fit.h); starts fitting the current layout in the background (FitJob): 202 with its progress, 400 bad options, 409 while a fit runs, 422 when its memory estimate exceeds the budget |
//! | GET /api/fit/limits | what the page bounds its fit options by: {"memory_budget", "quads", "largest_control_points"} |
//! | GET /api/fit/progress | the running fit's progress, else how the last one ended (FitJob::progress_json), else {"state": "idle"} |
//! | POST /api/fit/cancel | stops the running fit: 200 with its progress ("cancelling"), 409 when none runs |
//! | GET /api/fit | the last fit's summary (stale when the layout changed since); 404 before the first fit |
//! | GET /api/fit/surface | the fitted surfaces at the mesh's vertices with their deviation (fit_surface_json); 404 before a fit |
//! | GET /api/fit.step, /api/fit.iges | download: the last fit as STEP / IGES; 404 before a fit, 409 when it is stale |
//!
//! While a fit runs, edits, undo and redo get 409 ("a fit is running"); everything else answers.
//! A fit that ends becomes the last fit at the next request.
//!
//! Anything else is 404 (405 for a known route with another method). Bodies larger than
//! `max_body` get 413; POST bodies must be `application/json` (415 otherwise: a page of another
//! site cannot send that without the browser asking first, which this server never allows);
//! a Host header other than the allowed ones gets 403 (DNS rebinding).
//!
//! A bad request is the client's fault and gets a 4xx with the reason: a body that is not UTF-8 or
//! not JSON, or holds a number too large for a double (`1e999`), is 400 before any route sees it;
//! non-finite, ill-typed or out-of-range values are the routes' 400 / 422. Error messages are
//! valid UTF-8 whatever bytes the request held (invalid bytes become U+FFFD). 500 means a fault of
//! the server itself (an exception no route expects): it is logged through ApiOptions::log with the
//! request's method and path.

#include <memory>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshfit/layout/edit_transaction.h"
#include "viewer/fit_job.h"
#include "viewer/view_fit.h"
#include "viewer/view_session.h"
#include "viewer/web_assets.h"

namespace meshfit::view {

struct ApiRequest {
  std::string method;  //!< "GET", "POST", ...
  std::string path;    //!< without the query
  std::string body;
  std::string content_type;
  std::string host;    //!< the Host header; empty: not checked
};

struct ApiResponse {
  int status = 200;
  std::string content_type;
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  //! The body parsed as JSON (for tests and callers that want the value).
  nlohmann::json json() const { return nlohmann::json::parse(body); }
};

struct ApiOptions {
  std::size_t max_body = 1 << 20;        //!< larger request bodies get 413
  std::vector<std::string> allowed_hosts;  //!< Host headers accepted; empty: any
  std::string title = "mesh";            //!< the input's name, shown by the page
  //! Fits whose memory estimate (estimate_fit_memory) exceeds this are refused; 0: half of the
  //! machine's memory (default_memory_budget).
  std::size_t memory_budget = 0;
  //! Where internal faults (the 500 answers) are reported, one line each; empty: standard error.
  std::function<void(const std::string&)> log;
};

class ViewApi {
 public:
  ViewApi(ViewSession session, WebAssets assets, ApiOptions options = {});
  //! Cancels a running fit and waits for it.
  ~ViewApi();

  //! Answers one request. Safe to call from several threads (one request at a time is served).
  ApiResponse handle(const ApiRequest& request);

  //! Sets the Host headers accepted (the server knows its port only once bound).
  void set_allowed_hosts(std::vector<std::string> hosts);
  const ApiOptions& options() const { return options_; }
  //! Asks a running fit to stop (SIGTERM); returns whether one was running.
  bool cancel_fit();

 private:
  ApiResponse route(const ApiRequest& request);
  void log(const std::string& line) const;
  //! The session's summary; "fit_limits" is null unless `with_limits` (it quadrangulates a copy of
  //! a layout not seen before: a tenth of a second on 100k faces, which an edit's answer leaves out).
  nlohmann::json summary(bool with_limits = true);
  //! The last fit is of a state other than the current one.
  bool fit_stale() const;
  //! Takes the outcome of a fit that has ended: its fit becomes the last fit.
  void collect_fit();
  //! The running fit's progress, else the last one's end, else {"state": "idle"}.
  nlohmann::json fit_progress() const;
  //! The current layout's patches made all quads (kept per state and quadrangulation option).
  std::size_t quad_patches(const ViewFitOptions& options);
  //! {"memory_budget", "quads", "largest_control_points"}: what the page bounds its fit options by.
  nlohmann::json fit_limits();

  std::mutex mutex_;
  ViewSession session_;
  std::shared_ptr<const ViewFit> fit_;  //!< the last fit, or null
  std::unique_ptr<FitJob> job_;          //!< the running fit (or one ended, not collected yet), or null
  nlohmann::json last_job_;              //!< the progress of the last fit that ended, or null
  std::size_t memory_budget_ = 0;
  //! Per state of the history (and quadrangulation option) seen, its patches made all quads.
  struct QuadCount {
    std::weak_ptr<const ViewState> state;
    bool walk = false;
    std::size_t quads = 0;
  };
  std::vector<QuadCount> quad_counts_;
  WebAssets assets_;
  ApiOptions options_;
};

//! The JSON error body and status; bytes of `message` that are not UTF-8 become U+FFFD.
ApiResponse error_response(int status, const std::string& message);
//! A refused edit: 422 with the reason and, when it names a place, "at": [x, y, z].
ApiResponse refused_response(const EditRefused& e);

//! The offset of the first byte of `text` that is not part of a well-formed UTF-8 sequence
//! (overlong forms, surrogates and code points past U+10FFFF are not), or nothing when it is all UTF-8.
std::optional<std::size_t> invalid_utf8_offset(std::string_view text);

}  // namespace meshfit::view
