#pragma once
//! \file
//! Internal to the fit module: the position of each of a patch's vertices in its vertex list, as a
//! per-thread array over the mesh's vertices (O(1) lookups; set and cleared in the list's size, so
//! many small patches cost nothing extra).

#include <cstdint>
#include <vector>

#include "meshfit/core/types.h"

namespace meshfit::detail {

class VertexIndex {
 public:
  //! \pre no other VertexIndex is alive on this thread (so no TBB algorithm runs, and no task is
  //!      stolen, during its life); vertex ids < n_vertices.
  VertexIndex(std::size_t n_vertices, const std::vector<Vertex>& vertices) : vertices_(vertices), slots_(storage()) {
    if (slots_.size() < n_vertices) slots_.resize(n_vertices, -1);
    for (std::size_t i = 0; i < vertices_.size(); ++i)
      if (slots_[vertices_[i].index()] < 0) slots_[vertices_[i].index()] = static_cast<std::int32_t>(i);
  }
  ~VertexIndex() {
    for (const Vertex v : vertices_) slots_[v.index()] = -1;
  }
  VertexIndex(const VertexIndex&) = delete;
  VertexIndex& operator=(const VertexIndex&) = delete;

  //! Position of v's first occurrence in the list; -1 when v is not in it.
  std::int32_t operator[](Vertex v) const { return slots_[v.index()]; }
  bool contains(Vertex v) const { return slots_[v.index()] >= 0; }

 private:
  static std::vector<std::int32_t>& storage() {
    thread_local std::vector<std::int32_t> slots;
    return slots;
  }
  const std::vector<Vertex>& vertices_;
  std::vector<std::int32_t>& slots_;
};

}  // namespace meshfit::detail
