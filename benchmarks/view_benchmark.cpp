// `meshfit view` responsiveness: one edit plus the refit, through the viewer's API layer
// (ViewApi::handle, as the server calls it), on ~100k-face meshes. The target is "well under a
// second" for the edit and the refit of the affected patches.
//
// BM_ViewEditAndRefit: each iteration moves a corner a few vertices along one of its curves (POST
// /api/edit) and fits (POST /api/fit, 8 control points, the default options): the partial refit of
// fit_layout's partial refit (src/meshfit/fit/partial_refit.h), which fits only the patches the move changed, their curves shared with
// the others fixed, and projects only their vertices again. Outside the timing it then undoes the
// edit and fits the original layout again (so the timed fit is never a reuse).
// BM_ViewEditAndFullRefit: the same, but the fit outside the timing is of other options (7 control
// points), so the timed fit refits every patch (what the viewer did before the partial refit).
// The edit alone is timed too. Counters: faces, patches, refitted patches, and the last fit's steps
// (seconds): quadrangulate, cut, fit (the changed patches' fit and the assembly), deviation.

#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "benchmark_meshes.h"
#include "corner_move.h"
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

// A POST that must succeed; a fit (which runs in the background) is waited for, and its summary
// returned.
view::ApiResponse post(view::ViewApi& api, const std::string& path, const std::string& body) {
  view::ApiResponse r = api.handle({"POST", path, body, "application/json", ""});
  if (path == "/api/fit" && r.status == 202) {
    std::string state = "running";
    while (state == "running") {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      state = api.handle({"GET", "/api/fit/progress", "", "", ""}).json()["state"].get<std::string>();
    }
    r = api.handle({"GET", "/api/fit", "", "", ""});
    if (state != "done") r.status = 500;
  }
  if (r.status != 200) throw std::runtime_error(path + ": " + r.body);
  return r;
}

// An icosphere of level 6 (81,920 faces), the dev corpus' bunny00 (75,408 faces) or bear
// Loop-subdivided once (110,592 faces); segmented as `meshfit view` does by default (tiles of at
// most 0.1 of the diagonal and 200 faces, corners on creases of 45 degrees), made all quads in the
// session ({"op": "quadrangulate"}: on a layout with triangles, the fit's quadrangulation pairs
// them by a global matching, which a corner move may change far away, so that most patches change
// and the viewer would fit them all, were the fit not to prefer the previous fit's pairs), a first
// fit, and a corner move that the library accepts. "+triangles": the session's layout keeps its
// triangles (the viewer's state after segmenting), so each fit quadrangulates them, preferring the
// previous fit's pairs.
Fixture& fixture(const std::string& which) {
  static std::map<std::string, Fixture> cache;
  if (auto it = cache.find(which); it != cache.end()) return it->second;
  Fixture& f = cache[which];  // built in place: the API (its mutex) does not move
  const bool keep_triangles = which.ends_with("+triangles");
  const std::string base = keep_triangles ? which.substr(0, which.size() - std::string("+triangles").size()) : which;
  if (base == "icosphere6") {
    f.mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(shapes::icosphere(6)).mesh);
  } else {
    const SurfaceMesh* m = base == "bear_loop1" ? bench::subdivided_corpus_mesh("bear.off", 1) : bench::subdivided_bunny(0);
    if (!m) throw std::runtime_error("no dev corpus: run scripts/setup");
    f.mesh = std::shared_ptr<const SurfaceMesh>(std::shared_ptr<const SurfaceMesh>(), m);
  }
  SegmentLayoutOptions segmentation;
  segmentation.tiles.tiles.max_tile_radius = 0.1;
  segmentation.tiles.tiles.min_tile_faces = 200;
  segmentation.tiles.tiles.crease_angle = 45;
  view::ViewSession session(f.mesh, {}, segmentation);
  if (!keep_triangles) session.apply({{"op", "quadrangulate"}});
  // The first interior corner whose move along one of its curves the library accepts.
  if (const auto op = test::corner_move(session)) f.move = op->dump();
  if (f.move.empty()) throw std::runtime_error("no corner of the layout can be moved");
  f.api.emplace(std::move(session), view::WebAssets());
  post(*f.api, "/api/fit", "{}");
  return f;
}

const char* mesh_name(std::int64_t i) {
  static const char* const names[] = {"icosphere6", "bunny00", "bear_loop1", "bear_loop1+triangles"};
  return names[i];
}

// Faces, fitted patches, and the last fit's steps (seconds) as counters.
void set_counters(benchmark::State& state, Fixture& f) {
  const nlohmann::json s = f.api->handle({"GET", "/api/session", "", "", ""}).json();
  state.counters["faces"] = s["mesh"]["faces"].get<double>();
  const view::ApiResponse fit = f.api->handle({"GET", "/api/fit", "", "", ""});
  if (fit.status == 200) {
    const nlohmann::json j = fit.json();
    state.counters["patches"] = j["patches"].get<double>();
    state.counters["refitted"] = j["refitted"].get<double>();
    for (const auto& [step, seconds] : j["step_seconds"].items()) state.counters[step + "_s"] = seconds.get<double>();
  }
  state.SetLabel(mesh_name(state.range(0)));
}

// The timed edit and fit; `previous_options` the options of the fit outside the timing.
void edit_and_fit(benchmark::State& state, const std::string& previous_options) {
  Fixture& f = fixture(mesh_name(state.range(0)));
  post(*f.api, "/api/fit", previous_options);
  for (auto _ : state) {
    post(*f.api, "/api/edit", f.move);
    benchmark::DoNotOptimize(post(*f.api, "/api/fit", "{}").body.size());
    // Back to the unedited layout and a fit of it, so that the next edit's fit is not a reuse.
    state.PauseTiming();
    set_counters(state, f);
    post(*f.api, "/api/undo", "");
    post(*f.api, "/api/fit", previous_options);
    state.ResumeTiming();
  }
}

void BM_ViewEditAndRefit(benchmark::State& state) { edit_and_fit(state, "{}"); }
BENCHMARK(BM_ViewEditAndRefit)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3)->Repetitions(3);

void BM_ViewEditAndFullRefit(benchmark::State& state) { edit_and_fit(state, R"({"control_points": 7})"); }
BENCHMARK(BM_ViewEditAndFullRefit)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2)->Repetitions(3);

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
BENCHMARK(BM_ViewEdit)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3)->Repetitions(3);

}  // namespace
