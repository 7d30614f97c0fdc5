#pragma once
// Internal: outgoing halfedges per vertex in compressed rows, shared by the mesh builder
// and SurfaceMesh::from_triangles.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace meshfit::detail {

struct OutgoingHalfedges {
  std::vector<std::int32_t> offsets;    // #V+1
  std::vector<std::int32_t> halfedges;  // 3*#F; halfedge 3f+i leaves triangle f's i-th vertex
};

OutgoingHalfedges outgoing_halfedges(std::size_t n_vertices, std::span<const std::array<std::int32_t, 3>> triangles);

}  // namespace meshfit::detail
