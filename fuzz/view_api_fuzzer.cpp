// The editor's API (ViewApi::handle, what the HTTP server hands every request to) on arbitrary
// requests, each input a fresh session on the fixed mesh. An input is one or more requests separated
// by a line "--"; a request is a line "METHOD PATH [CONTENT-TYPE]" (content type application/json when
// left out) followed by its body. Every answer must be a JSON error body or a route's answer, never
// an exception, and never 500: a bad request is the client's fault (4xx with the reason).
// Fits whose options are accepted are skipped: they run the fitting pipeline, which is not request
// parsing, and their cost grows with the options up to minutes.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "meshfit/core/error.h"
#include "viewer/array_bundle.h"
#include "viewer/view_api.h"
#include "viewer/view_fit.h"

namespace {

using meshfit::view::ApiRequest;

std::vector<ApiRequest> split_requests(std::string_view text) {
  std::vector<ApiRequest> requests;
  for (;;) {
    const std::size_t end = text.find("\n--\n");
    const std::string_view piece = text.substr(0, end);
    const std::size_t nl = piece.find('\n');
    const std::string_view head = piece.substr(0, nl);
    ApiRequest r;
    const std::size_t s1 = head.find(' ');
    r.method = std::string(head.substr(0, s1));
    if (s1 != std::string_view::npos) {
      const std::string_view rest = head.substr(s1 + 1);
      const std::size_t s2 = rest.find(' ');
      r.path = std::string(rest.substr(0, s2));
      r.content_type = s2 == std::string_view::npos ? "application/json" : std::string(rest.substr(s2 + 1));
    }
    if (nl != std::string_view::npos) r.body = std::string(piece.substr(nl + 1));
    requests.push_back(std::move(r));
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 4);
  }
  return requests;
}

bool fit_would_run(const ApiRequest& r) {
  if (r.method != "POST" || r.path != "/api/fit") return false;
  const nlohmann::json j = r.body.empty() ? nlohmann::json() : nlohmann::json::parse(r.body, nullptr, false);
  if (j.is_discarded()) return false;
  try {
    (void)meshfit::view::fit_options_from_json(j);
    return true;
  } catch (const meshfit::view::MalformedOp&) {
    return false;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const meshfit::view::ViewSession session(meshfit::fuzz::fixed_mesh(), {});
  static const meshfit::view::WebAssets page({{"/", "text/html; charset=utf-8", "<!doctype html><title>t</title>"},
                                               {"/main.js", "application/javascript; charset=utf-8", "export {};"}});
  meshfit::view::ViewApi api(session, page);
  for (const ApiRequest& request : split_requests(meshfit::fuzz::as_text(data, size))) {
    if (fit_would_run(request)) continue;
    const meshfit::view::ApiResponse response = api.handle(request);
    if (response.status < 200 || response.status >= 500) std::abort();
    if (page.find(request.path) == nullptr || request.method != "GET") {
      // Every API answer is JSON or an array bundle that reads back (the page's files are neither).
      if (response.content_type == meshfit::view::array_bundle_content_type) {
        try {
          (void)meshfit::view::read_array_bundle(response.body);
        } catch (const meshfit::InvalidInputError&) {
          std::abort();
        }
      } else if (nlohmann::json::parse(response.body, nullptr, false).is_discarded()) {
        std::abort();
      }
    }
  }
  return 0;
}
