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
#include "viewer/array_bundle.h"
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

//! GET /api/layout's answer (an array bundle) as one JSON document: the bundle's JSON with each
//! curve's points as "xyz" (3 floats per point) and the cut's arrays as "cut": {"added_positions",
//! "triangles" (made from GET /api/mesh's and the split faces' pieces), "face_patch"} (JSON arrays).
inline nlohmann::json layout_document(view::ViewApi& api) {
  const view::ApiResponse r = api.handle({"GET", "/api/layout", "", "", ""});
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.content_type, view::array_bundle_content_type);
  const view::ReadBundle b = view::read_array_bundle(r.body);
  nlohmann::json d = b.document;
  const std::vector<float> points = b.float32("curve_points");
  for (auto& c : d["curves"]) {
    const std::size_t first = c["points"][0], count = c["points"][1];
    EXPECT_LE(3 * (first + count), points.size());
    c["xyz"] = std::vector<float>(points.begin() + static_cast<std::ptrdiff_t>(3 * first), points.begin() + static_cast<std::ptrdiff_t>(3 * (first + count)));
  }
  const nlohmann::json mesh = api.handle({"GET", "/api/mesh", "", "", ""}).json();
  EXPECT_EQ(mesh["hash"], d["hash"]);
  const std::vector<std::uint32_t> base = decode<std::uint32_t>(mesh["triangles"]);
  const std::vector<std::uint32_t> split = b.uint32("cut_split_faces"), ends = b.uint32("cut_split_ends"), pieces = b.uint32("cut_split_triangles");
  EXPECT_EQ(split.size(), ends.size());
  std::vector<std::uint32_t> triangles;
  std::size_t k = 0;
  for (std::size_t f = 0; 3 * f < base.size(); ++f) {
    if (k < split.size() && split[k] == f) {
      for (std::size_t t = 3 * (k ? ends[k - 1] : 0); t < 3 * ends[k] && t < pieces.size(); ++t) triangles.push_back(pieces[t]);
      ++k;
    } else {
      triangles.insert(triangles.end(), base.begin() + static_cast<std::ptrdiff_t>(3 * f), base.begin() + static_cast<std::ptrdiff_t>(3 * f + 3));
    }
  }
  EXPECT_EQ(k, split.size()) << "split faces not ascending or past the mesh";
  d["cut"]["added_positions"] = b.float32("cut_added_positions");
  d["cut"]["triangles"] = triangles;
  d["cut"]["face_patch"] = b.int32("cut_face_patch");
  return d;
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
