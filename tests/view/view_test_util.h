#pragma once
// Sessions on meshes made in code, for the viewer tests.

#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "viewer/view_api.h"
#include "viewer/base64.h"
#include "viewer/view_session.h"

namespace meshfit::test {

inline std::shared_ptr<const SurfaceMesh> shape_mesh(const PolygonSoup& soup) {
  return std::make_shared<const SurfaceMesh>(build_mesh_or_throw(soup).mesh);
}

//! A session on the sphere, no user corners.
inline view::ViewSession sphere_session() { return view::ViewSession(shape_mesh(shapes::icosphere(3)), {}); }

//! {"op": name, "at": p}
inline nlohmann::json point_op(const char* name, const Vec3& p) { return {{"op", name}, {"at", {p.x(), p.y(), p.z()}}}; }

//! A base64 typed array of the API (float32, uint32, int32) as values.
template <class T>
std::vector<T> decode(const nlohmann::json& b64) {
  const std::vector<std::uint8_t> bytes = view::base64_decode(b64.get<std::string>());
  EXPECT_EQ(bytes.size() % sizeof(T), 0u);
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

//! POST /api/fit with `body` and waits for the fit in the background to end: GET /api/fit's answer
//! when it ended with a fit, its error (FitJob's status and message) when it failed or was
//! cancelled, and the POST's own answer when that was not 202 (refused before it started).
inline view::ApiResponse fit_and_wait(view::ViewApi& api, const std::string& body) {
  const view::ApiResponse started = api.handle({"POST", "/api/fit", body, "application/json", ""});
  if (started.status != 202) return started;
  for (;;) {
    const nlohmann::json p = api.handle({"GET", "/api/fit/progress", "", "", ""}).json();
    const std::string state = p["state"].get<std::string>();
    if (state == "done") return api.handle({"GET", "/api/fit", "", "", ""});
    if (state == "failed" || state == "cancelled") return view::error_response(p["status"].get<int>(), p["error"].get<std::string>());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

//! The API's default options but a request body limit of `max_body` bytes.
inline view::ApiOptions with_max_body(std::size_t max_body) {
  view::ApiOptions o;
  o.max_body = max_body;
  return o;
}

//! A page of two files, enough to test serving them.
inline view::WebAssets small_page() {
  return view::WebAssets({{"/", "text/html; charset=utf-8", "<!doctype html><title>t</title>"},
                          {"/main.js", "application/javascript; charset=utf-8", "export {};"}});
}

}  // namespace meshfit::test
