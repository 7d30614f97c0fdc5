#include "meshfit/mesh/detail/connectivity.h"

#include <algorithm>

namespace meshfit::detail {

namespace {

// Buckets are a handful of items (about 6 halfedges per vertex): insertion sort, std::sort for big ones.
template <class T>
void sort_small(std::span<T> s) {
  if (s.size() > 24) {
    std::sort(s.begin(), s.end());
    return;
  }
  for (std::size_t i = 1; i < s.size(); ++i) {
    const T x = s[i];
    std::size_t j = i;
    for (; j > 0 && x < s[j - 1]; --j) s[j] = s[j - 1];
    s[j] = x;
  }
}

}  // namespace

EdgeMatch match_edges(std::size_t n_vertices, std::span<const Triangle> triangles) {
  // Each halfedge a->b goes to the bucket of min(a, b) as (max(a, b), halfedge, a > b): sorting a
  // bucket puts the halfedges of one edge next to each other, ascending.
  const std::size_t nh = 3 * triangles.size();
  auto buckets = bucket_by_key<std::uint64_t>(n_vertices, nh, [&](auto&& emit) {
    for (std::size_t f = 0; f < triangles.size(); ++f) {
      const Triangle& t = triangles[f];
      for (std::size_t i = 0; i < 3; ++i) {
        const std::int32_t a = t[i], b = t[i == 2 ? 0 : i + 1];
        const auto h = static_cast<std::uint64_t>(3 * f + i);
        emit(std::min(a, b), (static_cast<std::uint64_t>(std::max(a, b)) << 32) | (h << 1) | (a > b ? 1u : 0u));
      }
    }
  });
  EdgeMatch m;
  m.partner.assign(nh, -1);
  auto halfedge_of = [](std::uint64_t e) { return static_cast<std::int32_t>((e & 0xffffffffu) >> 1); };
  for (std::size_t v = 0; v < n_vertices; ++v) {
    const std::span<std::uint64_t> s = buckets.bucket(v);
    sort_small(s);
    for (std::size_t i = 0; i < s.size();) {
      std::size_t j = i + 1;
      while (j < s.size() && (s[j] >> 32) == (s[i] >> 32)) ++j;
      if (j - i == 2) {
        const auto g = halfedge_of(s[i]), h = halfedge_of(s[i + 1]);
        m.partner[static_cast<std::size_t>(g)] = h;
        m.partner[static_cast<std::size_t>(h)] = g;
        if ((s[i] & 1) == (s[i + 1] & 1)) ++m.same_direction;
      } else if (j - i > 2) {
        std::vector<std::int32_t>& edge = m.crowded.emplace_back();
        for (std::size_t k = i; k < j; ++k) edge.push_back(halfedge_of(s[k]));
      }
      i = j;
    }
  }
  return m;
}

std::vector<VertexStart> vertex_starts(std::size_t n_vertices, std::span<const Triangle> triangles,
                                       std::span<const std::int32_t> opposite) {
  std::vector<VertexStart> starts(n_vertices);
  const auto nh = static_cast<std::int32_t>(3 * triangles.size());
  for (std::int32_t h = 0; h < nh; ++h) {
    VertexStart& s = starts[static_cast<std::size_t>(tail_vertex(triangles, h))];
    ++s.degree;
    if (opposite[static_cast<std::size_t>(h)] < 0) {
      ++s.boundary;
      s.start = h;
    } else if (s.start < 0) {
      s.start = h;
    }
  }
  return starts;
}

std::vector<std::int32_t> bad_vertices(std::span<const VertexStart> starts, std::span<const std::int32_t> opposite) {
  std::vector<std::int32_t> bad;
  for (std::size_t v = 0; v < starts.size(); ++v) {
    const VertexStart& s = starts[v];
    bool ok = s.degree > 0 && s.boundary <= 1;
    if (ok) {
      // Around the fan: counter-clockwise until the boundary or back at the start.
      std::int32_t count = 0, h = s.start;
      do {
        ++count;
        h = opposite[static_cast<std::size_t>(prev_halfedge(h))];
      } while (h >= 0 && h != s.start && count <= s.degree);
      ok = count == s.degree;
    }
    if (!ok) bad.push_back(static_cast<std::int32_t>(v));
  }
  return bad;
}

OutgoingHalfedges outgoing_halfedges(std::size_t n_vertices, std::span<const Triangle> triangles) {
  auto buckets = bucket_by_key<std::int32_t>(n_vertices, 3 * triangles.size(), [&](auto&& emit) {
    for (std::size_t f = 0; f < triangles.size(); ++f)
      for (std::size_t i = 0; i < 3; ++i) emit(triangles[f][i], static_cast<std::int32_t>(3 * f + i));
  });
  OutgoingHalfedges out;
  out.offsets.reserve(n_vertices + 1);
  out.offsets.push_back(0);
  out.offsets.insert(out.offsets.end(), buckets.ends.begin(), buckets.ends.end());
  out.halfedges = std::move(buckets.items);
  return out;
}

}  // namespace meshfit::detail
