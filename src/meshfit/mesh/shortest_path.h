#pragma once
//! \file
//! Shortest paths along mesh edges (Dijkstra on the vertex graph, edge length as cost).

#include <functional>
#include <vector>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

struct EdgePathOptions {
  //! Edges the path may use, given by a halfedge of the edge (all when empty).
  std::function<bool(Halfedge)> allowed;
};

//! The shortest chain of vertices from `from` to `to` along allowed edges, both ends included;
//! empty when `to` cannot be reached. Ties are broken by vertex index, so the result is deterministic.
std::vector<Vertex> shortest_edge_path(const SurfaceMesh& mesh, Vertex from, Vertex to, const EdgePathOptions& options = {});

}  // namespace meshfit
