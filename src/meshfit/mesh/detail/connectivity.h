#pragma once
// Internal: the connectivity passes shared by the mesh builder and SurfaceMesh::from_triangles.
// Halfedge 3f+i of a triangle list runs from triangle f's i-th vertex to its (i+1)-th.
// Every pass is linear: counting sorts by vertex instead of comparison sorts or hash maps.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace meshfit::detail {

using Triangle = std::array<std::int32_t, 3>;

inline std::int32_t next_halfedge(std::int32_t h) { return h % 3 == 2 ? h - 2 : h + 1; }
inline std::int32_t prev_halfedge(std::int32_t h) { return h % 3 == 0 ? h + 2 : h - 1; }
inline std::int32_t tail_vertex(std::span<const Triangle> t, std::int32_t h) {
  return t[static_cast<std::size_t>(h / 3)][static_cast<std::size_t>(h % 3)];
}
inline std::int32_t head_vertex(std::span<const Triangle> t, std::int32_t h) { return tail_vertex(t, next_halfedge(h)); }

//! Items grouped by a key in 0..n_keys-1 (a counting sort): bucket k is
//! items[k == 0 ? 0 : ends[k - 1] .. ends[k]), in the order the items were given.
template <class T>
struct Buckets {
  std::vector<std::int32_t> ends;  // n_keys
  std::vector<T> items;
  std::span<T> bucket(std::size_t k) {
    const auto b = static_cast<std::size_t>(k == 0 ? 0 : ends[k - 1]);
    return {items.data() + b, items.data() + static_cast<std::size_t>(ends[k])};
  }
};

//! Calls emit(key, item) for every item twice (count, then fill): emit must give the same
//! pairs in the same order both times.
template <class T, class ForEach>
Buckets<T> bucket_by_key(std::size_t n_keys, std::size_t n_items, ForEach&& for_each) {
  Buckets<T> b;
  b.ends.assign(n_keys, 0);
  for_each([&](std::int32_t key, const T&) { ++b.ends[static_cast<std::size_t>(key)]; });
  std::int32_t sum = 0;
  for (auto& e : b.ends) {
    const std::int32_t n = e;
    e = sum;  // start of the bucket while filling, its end afterwards
    sum += n;
  }
  b.items.resize(n_items);
  for_each([&](std::int32_t key, const T& item) { b.items[static_cast<std::size_t>(b.ends[static_cast<std::size_t>(key)]++)] = item; });
  return b;
}

//! Halfedges grouped by the undirected edge they lie on.
struct EdgeMatch {
  //! Per halfedge: the other halfedge of an edge that has exactly two, -1 otherwise (boundary or crowded).
  std::vector<std::int32_t> partner;
  //! Edges with 3 or more halfedges, each list ascending; edges ordered by (smaller, larger) vertex.
  std::vector<std::vector<std::int32_t>> crowded;
  //! Number of edges whose two halfedges run the same way (their triangles disagree on orientation).
  std::size_t same_direction = 0;
};

//! \pre every index in 0..n_vertices-1, no triangle repeats a vertex.
EdgeMatch match_edges(std::size_t n_vertices, std::span<const Triangle> triangles);

//! Where the walk around each vertex starts, as SurfaceMesh::vertex_halfedge.
struct VertexStart {
  std::int32_t start = -1;   // the (last) boundary outgoing halfedge, else the smallest outgoing one; -1: unused
  std::int32_t degree = 0;   // number of outgoing halfedges
  std::int32_t boundary = 0; // number of outgoing halfedges without opposite
};

//! \pre `opposite` is a valid pairing of the triangles' halfedges (opposite[opposite[h]] == h).
std::vector<VertexStart> vertex_starts(std::size_t n_vertices, std::span<const Triangle> triangles,
                                       std::span<const std::int32_t> opposite);

//! Vertices (ascending) that no triangle uses, or whose triangles do not form one fan
//! (several boundary halfedges leave them, or the walk from the start misses some).
std::vector<std::int32_t> bad_vertices(std::span<const VertexStart> starts, std::span<const std::int32_t> opposite);

//! Outgoing halfedges per vertex in compressed rows, each row ascending.
struct OutgoingHalfedges {
  std::vector<std::int32_t> offsets;    // #V+1
  std::vector<std::int32_t> halfedges;  // 3*#F
};

OutgoingHalfedges outgoing_halfedges(std::size_t n_vertices, std::span<const Triangle> triangles);

}  // namespace meshfit::detail
