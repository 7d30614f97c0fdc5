// `meshfit view` responsiveness (issue 8): one edit plus the refit, through the viewer's API layer
// (ViewApi::handle, as the server calls it), on a ~100k-face mesh. The target is "well under a
// second" for the edit and the refit of the affected patches; the fit is global (see
// src/viewer/view_fit.h), so the refit here is of every patch.
//
// Each iteration moves a corner to a neighbouring vertex (POST /api/edit) and fits (POST /api/fit,
// 8 control points, the default options), then undoes the edit and fits the original layout
// again outside the timing (so the timed fit is never a reuse). The edit alone is timed too, and
// the last fit's steps are counters (seconds): quadrangulate, cut, fit (fit_patches), deviation.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <optional>

#include "benchmark_meshes.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "viewer/view_api.h"

namespace {

using namespace meshfit;

struct Fixture {
  std::shared_ptr<const SurfaceMesh> mesh;
  std::optional<view::ViewApi> api;
  std::string move;  // the edit: {"op": "move_corner", ...}
};

view::ApiResponse post(view::ViewApi& api, const std::string& path, const std::string& body) {
  view::ApiResponse r = api.handle({"POST", path, body, "application/json", ""});
  if (r.status != 200) throw std::runtime_error(path + ": " + r.body);
  return r;
}

// An icosphere of level 6 (81,920 faces) or the Loop-subdivided bunny00 (75k faces x 4^k); the
// automatic segmentation, a first fit, and a corner move that the library accepts.
Fixture& fixture(const std::string& which) {
  static std::map<std::string, Fixture> cache;
  if (auto it = cache.find(which); it != cache.end()) return it->second;
  Fixture& f = cache[which];  // built in place: the API (its mutex) does not move
  if (which == "icosphere6") {
    f.mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(shapes::icosphere(6)).mesh);
  } else {
    const SurfaceMesh* m = bench::subdivided_bunny(0);
    if (!m) throw std::runtime_error("no dev corpus: run scripts/setup");
    f.mesh = std::shared_ptr<const SurfaceMesh>(std::shared_ptr<const SurfaceMesh>(), m);
  }
  f.api.emplace(view::ViewSession(f.mesh, {}), view::WebAssets());
  post(*f.api, "/api/fit", "{}");
  // The first interior corner whose move along one of its curves the library accepts.
  const view::ViewSession session(f.mesh, {});
  const PatchLayout& layout = session.current().layout;
  for (const Curve& c : layout.curves) {
    if (!c.alive || c.on_mesh_boundary() || c.path.size() < 8) continue;
    const Vec3 to = c.path[3].position(layout.base());  // the segmentation may have refined the mesh
    const nlohmann::json op = {{"op", "move_corner"}, {"corner", c.start.value()}, {"to", {to.x(), to.y(), to.z()}}};
    if (f.api->handle({"POST", "/api/edit", op.dump(), "application/json", ""}).status != 200) continue;
    post(*f.api, "/api/undo", "");
    f.move = op.dump();
    break;
  }
  if (f.move.empty()) throw std::runtime_error("no corner of the layout can be moved");
  return f;
}

const char* mesh_name(std::int64_t i) { return i == 0 ? "icosphere6" : "bunny00"; }

// Faces, fitted patches, and the last fit's steps (seconds) as counters.
void set_counters(benchmark::State& state, Fixture& f) {
  const nlohmann::json s = f.api->handle({"GET", "/api/session", "", "", ""}).json();
  state.counters["faces"] = s["mesh"]["faces"].get<double>();
  const view::ApiResponse fit = f.api->handle({"GET", "/api/fit", "", "", ""});
  if (fit.status == 200) {
    const nlohmann::json j = fit.json();
    state.counters["patches"] = j["patches"].get<double>();
    for (const auto& [step, seconds] : j["step_seconds"].items()) state.counters[step + "_s"] = seconds.get<double>();
  }
  state.SetLabel(mesh_name(state.range(0)));
}

void BM_ViewEditAndRefit(benchmark::State& state) {
  Fixture& f = fixture(mesh_name(state.range(0)));
  for (auto _ : state) {
    post(*f.api, "/api/edit", f.move);
    benchmark::DoNotOptimize(post(*f.api, "/api/fit", "{}").body.size());
    // Back to the unedited layout and its fit, so that the next edit's fit is not a reuse.
    state.PauseTiming();
    post(*f.api, "/api/undo", "");
    post(*f.api, "/api/fit", "{}");
    state.ResumeTiming();
  }
  set_counters(state, f);
}
BENCHMARK(BM_ViewEditAndRefit)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2)->Repetitions(3);

void BM_ViewEdit(benchmark::State& state) {
  Fixture& f = fixture(mesh_name(state.range(0)));
  for (auto _ : state) {
    post(*f.api, "/api/edit", f.move);
    state.PauseTiming();
    post(*f.api, "/api/undo", "");
    state.ResumeTiming();
  }
  set_counters(state, f);
}
BENCHMARK(BM_ViewEdit)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3)->Repetitions(3);

}  // namespace
