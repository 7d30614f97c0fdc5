#include "loop_subdivide.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>

#include "meshfit/core/assert.h"

namespace meshfit {

SurfaceMesh loop_subdivide(const SurfaceMesh& mesh, int iterations) {
  MESHFIT_ENSURE(iterations >= 0, "negative subdivision count " << iterations);
  if (iterations == 0 || mesh.empty()) return mesh;
  using OmMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;
  OmMesh om;
  std::vector<OmMesh::VertexHandle> handles;
  handles.reserve(mesh.n_vertices());
  for (const Vec3& p : mesh.positions())
    handles.push_back(om.add_vertex(OmMesh::Point(p.x(), p.y(), p.z())));
  for (const auto& t : mesh.triangles()) {
    const auto fh = om.add_face(handles[static_cast<std::size_t>(t[0])], handles[static_cast<std::size_t>(t[1])],
                                handles[static_cast<std::size_t>(t[2])]);
    MESHFIT_ENSURE(fh.is_valid(), "OpenMesh refused a triangle of a valid mesh");
  }
  OpenMesh::Subdivider::Uniform::LoopT<OmMesh> loop;
  loop.attach(om);
  loop(static_cast<std::size_t>(iterations));
  loop.detach();

  std::vector<Vec3> positions;
  positions.reserve(om.n_vertices());
  for (const auto vh : om.vertices()) {
    const auto& p = om.point(vh);
    positions.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<std::array<std::int32_t, 3>> triangles;
  triangles.reserve(om.n_faces());
  for (const auto fh : om.faces()) {
    std::array<std::int32_t, 3> t{};
    int i = 0;
    for (const auto vh : om.fv_range(fh)) t[static_cast<std::size_t>(i++)] = vh.idx();
    triangles.push_back(t);
  }
  return SurfaceMesh::from_triangles(std::move(positions), std::move(triangles));
}

}  // namespace meshfit
