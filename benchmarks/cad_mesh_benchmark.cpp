// CAD tessellations made in code (tests/support/cad_meshes.h: OpenCASCADE solids meshed by
// BRepMesh at a coarse and a fine deflection): the generator itself, and the automatic
// segmentation (library defaults) on each, as a modeller's STL would reach it (built as an
// STL-style soup: coincident vertices merged). A segmentation that fails is a skipped run naming why.

#include <benchmark/benchmark.h>

#include <exception>
#include <memory>
#include <string>

#include "support/cad_meshes.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/build_mesh.h"

namespace {

using namespace meshfit;

std::shared_ptr<const SurfaceMesh> surface_of(const test::CadTriangles& t) {
  PolygonSoup soup;
  soup.source = "cad mesh";
  soup.merge_coincident_vertices = true;
  for (const auto& p : t.points) soup.positions.emplace_back(p[0], p[1], p[2]);
  for (const auto& f : t.triangles) {
    const std::int64_t face[3] = {f[0], f[1], f[2]};
    soup.add_face(face);
  }
  return std::make_shared<const SurfaceMesh>(build_mesh_or_throw(std::move(soup)).mesh);
}

void tessellate(benchmark::State& state, const test::CadMeshSpec& spec) {
  std::size_t triangles = 0;
  for (auto _ : state) triangles = test::make_cad_mesh(spec).triangles.size();
  state.counters["triangles"] = static_cast<double>(triangles);
}

void segment(benchmark::State& state, const test::CadMeshSpec& spec) {
  const auto mesh = surface_of(test::make_cad_mesh(spec));
  std::size_t patches = 0;
  for (auto _ : state) {
    try {
      patches = segment_layout(mesh, SegmentLayoutOptions{}).rough.layout.n_alive_patches();
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
  }
  state.counters["faces"] = static_cast<double>(mesh->n_faces());
  state.counters["patches"] = static_cast<double>(patches);
}

// One benchmark per generated mesh and stage: BM_CadMesh_Tessellate/<name>, BM_CadMesh_Segment/<name>.
const bool registered = [] {
  for (const auto& spec : test::cad_mesh_specs()) {
    benchmark::RegisterBenchmark(("BM_CadMesh_Tessellate/" + spec.name).c_str(), tessellate, spec)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_CadMesh_Segment/" + spec.name).c_str(), segment, spec)->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
