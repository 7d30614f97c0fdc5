#include "meshfit/mesh/topology.h"

#include "meshfit/core/assert.h"

namespace meshfit {

FaceComponents face_components(const SurfaceMesh& mesh) {
  FaceComponents r;
  r.component.assign(mesh.n_faces(), -1);
  std::vector<std::int32_t> stack;
  for (std::size_t seed = 0; seed < mesh.n_faces(); ++seed) {
    if (r.component[seed] >= 0) continue;
    const auto c = static_cast<std::int32_t>(r.count++);
    r.component[seed] = c;
    stack.push_back(static_cast<std::int32_t>(seed));
    while (!stack.empty()) {
      const Face f(stack.back());
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const Face g = mesh.adjacent_face(f, i);
        if (g.valid() && r.component[g.index()] < 0) {
          r.component[g.index()] = c;
          stack.push_back(g.value());
        }
      }
    }
  }
  return r;
}

Halfedge next_boundary_halfedge(const SurfaceMesh& mesh, Halfedge h) {
  MESHFIT_ASSERT(mesh.is_boundary(h), "not a boundary halfedge");
  // The boundary halfedge leaving the end of h is the start of the fan at that vertex.
  return mesh.vertex_halfedge(mesh.to_vertex(h));
}

std::vector<std::vector<Halfedge>> boundary_loops(const SurfaceMesh& mesh) {
  std::vector<std::vector<Halfedge>> loops;
  std::vector<char> seen(mesh.n_halfedges(), 0);
  for (std::size_t hs = 0; hs < mesh.n_halfedges(); ++hs) {
    const Halfedge start(hs);
    if (!mesh.is_boundary(start) || seen[hs]) continue;
    std::vector<Halfedge> loop;
    Halfedge h = start;
    do {
      seen[h.index()] = 1;
      loop.push_back(h);
      h = next_boundary_halfedge(mesh, h);
      MESHFIT_ENSURE(loop.size() <= mesh.n_halfedges(), "boundary loop does not close");
    } while (h != start);
    loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace meshfit
