// The pieces of the segmentation one by one (paper §2.2–2.3): the dual graph and its multi-source
// Dijkstra, one plane walk (curve smoothing) across the whole mesh, and cutting the mesh along
// such walks; on icospheres made in code and on the Loop-subdivided bunny (75k to 4.8M faces).

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "benchmark_meshes.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/layout/cut_mesh.h"
#include "meshfit/segmentation/dual_graph.h"
#include "meshfit/layout/plane_walk.h"

namespace {

using namespace meshfit;

const SurfaceMesh& icosphere(int level) {
  return bench::cached("ico" + std::to_string(level), [&] { return build_mesh_or_throw(shapes::icosphere(level)).mesh; });
}

// Runs `body` on the icosphere of the level in range(0), or on the subdivided bunny.
template <class Body>
void on_icosphere(benchmark::State& state, Body body) {
  body(state, icosphere(static_cast<int>(state.range(0))));
}
template <class Body>
void on_bunny(benchmark::State& state, Body body) {
  const SurfaceMesh* mesh = bench::subdivided_bunny(static_cast<int>(state.range(0)));
  if (!mesh) {
    state.SkipWithError("dev corpus missing: run scripts/setup");
    return;
  }
  body(state, *mesh);
}

void set_faces(benchmark::State& state, const SurfaceMesh& mesh) {
  state.counters["faces"] = static_cast<double>(mesh.n_faces());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(mesh.n_faces()));
}

// The dual graph and shortest paths from 8 faces spread over the index range, then 8 more.
void dijkstra(benchmark::State& state, const SurfaceMesh& mesh) {
  const auto n = static_cast<std::int32_t>(mesh.n_faces());
  std::vector<std::int32_t> first, second, changed;
  for (std::int32_t i = 0; i < 8; ++i) {
    first.push_back(static_cast<std::int32_t>((2 * i) * static_cast<std::int64_t>(n) / 16));
    second.push_back(static_cast<std::int32_t>((2 * i + 1) * static_cast<std::int64_t>(n) / 16));
  }
  for (auto _ : state) {
    const DualGraph graph = build_dual_graph(mesh);
    MultiSourceDijkstra d(graph);
    changed.clear();
    d.add_sources(first, changed);
    d.add_sources(second, changed);
    benchmark::DoNotOptimize(d.distances().data());
  }
  set_faces(state, mesh);
}

// A plane through two far-apart vertices and the bounding-box centre: the walk between the two
// vertices crosses the whole mesh, like a long layout curve being smoothed.
struct LongWalk {
  Vertex a, b;
  Vec3 origin, normal;
};
LongWalk long_walk(const SurfaceMesh& mesh) {
  Vec3 lo = mesh.positions()[0], hi = lo;
  for (const Vec3& p : mesh.positions()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  LongWalk w;
  double best_a = 1e300, best_b = 1e300;
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    const Vec3& p = mesh.positions()[v];
    if (p.x() - lo.x() < best_a) best_a = p.x() - lo.x(), w.a = Vertex(v);
    if (hi.x() - p.x() < best_b) best_b = hi.x() - p.x(), w.b = Vertex(v);
  }
  const Vec3 centre = (lo + hi) / 2 + Vec3(0, 0, 1e-3 * (hi - lo).norm());
  const auto plane = plane_through(mesh.position(w.a), mesh.position(w.b), centre);
  w.origin = plane ? plane->first : centre;
  w.normal = plane ? plane->second : Vec3::UnitZ();
  return w;
}

void walk(benchmark::State& state, const SurfaceMesh& mesh) {
  const LongWalk w = long_walk(mesh);
  std::size_t points = 0;
  for (auto _ : state) {
    const PlaneWalkResult r = walk_plane(mesh, w.a, w.b, w.origin, w.normal);
    if (!r.ok()) {
      state.SkipWithError(("plane walk failed: " + r.failure).c_str());
      return;
    }
    points = r.points.size();
    benchmark::DoNotOptimize(r.points.data());
  }
  state.counters["points"] = static_cast<double>(points);
  set_faces(state, mesh);
}

// The mesh cut along the long walk: every face is copied, the crossed ones split.
void cut(benchmark::State& state, const SurfaceMesh& mesh) {
  const LongWalk w = long_walk(mesh);
  const PlaneWalkResult r = walk_plane(mesh, w.a, w.b, w.origin, w.normal);
  if (!r.ok()) {
    state.SkipWithError(("plane walk failed: " + r.failure).c_str());
    return;
  }
  const std::vector<std::vector<SurfacePoint>> curves{r.points};
  std::size_t faces = 0;
  for (auto _ : state) {
    const CutResult c = cut_mesh(mesh, curves);
    faces = c.mesh.n_faces();
    benchmark::DoNotOptimize(c.face_origin.data());
  }
  state.counters["cut_faces"] = static_cast<double>(faces);
  set_faces(state, mesh);
}

void BM_Dijkstra_Icosphere(benchmark::State& s) { on_icosphere(s, dijkstra); }
void BM_Dijkstra_SubdividedBunny(benchmark::State& s) { on_bunny(s, dijkstra); }
void BM_WalkPlane_Icosphere(benchmark::State& s) { on_icosphere(s, walk); }
void BM_WalkPlane_SubdividedBunny(benchmark::State& s) { on_bunny(s, walk); }
void BM_CutMesh_Icosphere(benchmark::State& s) { on_icosphere(s, cut); }
void BM_CutMesh_SubdividedBunny(benchmark::State& s) { on_bunny(s, cut); }

BENCHMARK(BM_Dijkstra_Icosphere)->DenseRange(4, 8, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Dijkstra_SubdividedBunny)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WalkPlane_Icosphere)->DenseRange(4, 8, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WalkPlane_SubdividedBunny)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CutMesh_Icosphere)->DenseRange(4, 8, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CutMesh_SubdividedBunny)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
