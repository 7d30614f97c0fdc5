#include "meshfit/mesh/mesh_info.h"

#include "meshfit/mesh/topology.h"

namespace meshfit {

MeshInfo compute_mesh_info(const SurfaceMesh& mesh) {
  MeshInfo info;
  info.vertices = mesh.n_vertices();
  info.edges = mesh.n_edges();
  info.faces = mesh.n_faces();
  if (mesh.n_vertices() > 0) {
    info.bbox_min = info.bbox_max = mesh.positions()[0];
    for (const Vec3& p : mesh.positions()) {
      info.bbox_min = info.bbox_min.cwiseMin(p);
      info.bbox_max = info.bbox_max.cwiseMax(p);
    }
    info.diagonal = (info.bbox_max - info.bbox_min).norm();
  }
  double total = 0;
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) {
    const Halfedge h = mesh.halfedge(Edge(e));
    total += (mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h))).norm();
  }
  info.mean_edge_length = mesh.n_edges() ? total / static_cast<double>(mesh.n_edges()) : 0.0;

  const FaceComponents fc = face_components(mesh);
  info.components.resize(fc.count);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) ++info.components[static_cast<std::size_t>(fc.component[f])].faces;
  for (std::size_t e = 0; e < mesh.n_edges(); ++e)
    ++info.components[static_cast<std::size_t>(fc.component[mesh.face(mesh.halfedge(Edge(e))).index()])].edges;
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v)
    ++info.components[static_cast<std::size_t>(fc.component[mesh.face(mesh.vertex_halfedge(Vertex(v))).index()])].vertices;
  const auto loops = boundary_loops(mesh);
  info.boundary_loops = loops.size();
  for (const auto& loop : loops) ++info.components[static_cast<std::size_t>(fc.component[mesh.face(loop.front()).index()])].boundary_loops;
  for (auto& c : info.components) {
    c.euler_characteristic = static_cast<long>(c.vertices) - static_cast<long>(c.edges) + static_cast<long>(c.faces);
    c.genus = static_cast<int>((2 - static_cast<long>(c.boundary_loops) - c.euler_characteristic) / 2);
  }
  return info;
}

}  // namespace meshfit
