// One layout edit (paper §2.4) on meshes of growing size: every edit cuts the mesh along the
// curves, walks its planes and validates the whole result, so its cost grows with the mesh.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "benchmark_meshes.h"
#include "meshfit/layout/edit_corner.h"
#include "meshfit/layout/edit_curve.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"

namespace {

using namespace meshfit;

struct Fixture {
  PatchLayout layout;
  CurveId curve;      // an interior curve with a path of more than a few points
  Vec3 middle;        // a point of its path near the middle: re-routing through it is valid
  CornerId corner;    // an end of that curve, and a neighbouring vertex to move it to
  Vec3 next_to_corner;
};

const Fixture& fixture(int level) {
  static std::map<int, Fixture> cache;
  auto it = cache.find(level);
  if (it != cache.end()) return it->second;
  const SurfaceMesh& mesh = bench::cached("ico" + std::to_string(level), [&] { return build_mesh_or_throw(shapes::icosphere(level)).mesh; });
  Fixture f;
  f.layout = segment_layout(std::shared_ptr<const SurfaceMesh>(std::shared_ptr<const SurfaceMesh>(), &mesh)).rough.layout;
  for (std::size_t k = 0; k < f.layout.curves().size() && !f.curve.valid(); ++k) {
    const Curve& c = f.layout.curves()[k];
    if (!c.alive || c.on_mesh_boundary() || c.path.size() < 5 || !c.path.front().is_vertex()) continue;
    f.curve = CurveId(k);
    f.middle = c.path[c.path.size() / 2].position(mesh);
    f.corner = c.start;
    f.next_to_corner = mesh.position(mesh.to_vertex(mesh.vertex_halfedge(c.path.front().vertex)));  // the start corner's
  }
  return cache.emplace(level, std::move(f)).first->second;
}

// Times `edit` on a fresh copy of the fixture's layout.
template <class Edit>
void run(benchmark::State& state, Edit edit) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    PatchLayout l = f.layout;
    edit(l, f);
    benchmark::DoNotOptimize(l.curves().data());
  }
  state.counters["faces"] = static_cast<double>(f.layout.base().n_faces());
}

void BM_RerouteCurve_Icosphere(benchmark::State& state) {
  run(state, [](PatchLayout& l, const Fixture& f) { reroute_curve(l, f.curve, f.middle); });
}
BENCHMARK(BM_RerouteCurve_Icosphere)->DenseRange(4, 7, 1)->Unit(benchmark::kMillisecond);

void BM_MoveCorner_Icosphere(benchmark::State& state) {
  run(state, [](PatchLayout& l, const Fixture& f) { move_corner(l, f.corner, f.next_to_corner); });
}
BENCHMARK(BM_MoveCorner_Icosphere)->DenseRange(4, 7, 1)->Unit(benchmark::kMillisecond);

}  // namespace
