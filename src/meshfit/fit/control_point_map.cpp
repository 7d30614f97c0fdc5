#include "meshfit/fit/control_point_map.h"

#include <algorithm>
#include <map>
#include <numeric>

namespace meshfit {

int side_control_point(int side, int k, int n_u, int n_v) {
  switch (side) {
    case 0: return k * n_v;
    case 1: return (n_u - 1) * n_v + k;
    case 2: return (n_u - 1 - k) * n_v + (n_v - 1);
    default: return n_v - 1 - k;
  }
}

int inward_offset(int side, int n_v) {
  switch (side) {
    case 0: return 1;
    case 1: return -n_v;
    case 2: return -1;
    default: return n_v;
  }
}

int ControlPointMap::uniform_count() const {
  if (size.empty()) return 0;
  const int n = size.front()[0];
  for (const auto& s : size)
    if (s[0] != n || s[1] != n) return 0;
  return n;
}

int ControlPointMap::max_count() const {
  int m = 0;
  for (const auto& s : size) m = std::max({m, s[0], s[1]});
  return m;
}

CurveStrips curve_strips(const FitInput& input) {
  // Union-find over curve ids: a patch's opposite sides are one strip.
  std::vector<std::int32_t> parent(input.n_curves());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::int32_t c) {
    while (parent[static_cast<std::size_t>(c)] != c) c = parent[static_cast<std::size_t>(c)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(c)])];
    return c;
  };
  std::vector<bool> used(input.n_curves(), false);
  for (const auto& sides : input.patch_sides) {
    for (const PatchSide& s : sides) used[s.curve.index()] = true;
    for (int d = 0; d < 2; ++d) {
      const std::int32_t a = find(static_cast<std::int32_t>(sides[static_cast<std::size_t>(d)].curve.index()));
      const std::int32_t b = find(static_cast<std::int32_t>(sides[static_cast<std::size_t>(d + 2)].curve.index()));
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  CurveStrips strips;
  strips.strip.assign(input.n_curves(), -1);
  std::vector<std::int32_t> id_of_root(input.n_curves(), -1);
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    if (!used[c]) continue;
    std::int32_t& id = id_of_root[static_cast<std::size_t>(find(static_cast<std::int32_t>(c)))];
    if (id < 0) id = static_cast<std::int32_t>(strips.count++);
    strips.strip[c] = id;
  }
  return strips;
}

ControlPointMap number_control_points(const FitInput& input, int n, int degree, int boundary_rows) {
  const CurveStrips strips = curve_strips(input);
  return number_control_points(input, strips, std::vector<int>(strips.count, n), degree, boundary_rows);
}

ControlPointMap number_control_points(const FitInput& input, const CurveStrips& strips, const std::vector<int>& strip_counts,
                                      int degree, int boundary_rows) {
  ControlPointMap map;
  map.degree = degree;
  map.boundary_rows = boundary_rows;
  std::int32_t next = 0;
  std::map<std::int32_t, std::int32_t> corner;  // corner vertex -> unknown
  auto corner_unknown = [&](Vertex v) {
    auto [it, inserted] = corner.try_emplace(v.value(), next);
    if (inserted) ++next;
    return it->second;
  };
  map.curve.resize(input.n_curves());
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    if (strips.strip[c] < 0) continue;
    map.curve[c].assign(static_cast<std::size_t>(strip_counts[static_cast<std::size_t>(strips.strip[c])]), -1);
    map.curve[c].front() = corner_unknown(input.curve_vertices[c].front());
    map.curve[c].back() = corner_unknown(input.curve_vertices[c].back());
  }
  map.n_corners = static_cast<std::size_t>(next);
  for (auto& cps : map.curve)
    for (std::size_t k = 1; k + 1 < cps.size(); ++k) cps[k] = next++;
  map.patch.resize(input.n_patches());
  map.size.resize(input.n_patches());
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    const auto& sides = input.patch_sides[p];
    const int n_u = static_cast<int>(map.curve[sides[0].curve.index()].size()), n_v = static_cast<int>(map.curve[sides[1].curve.index()].size());
    map.size[p] = {n_u, n_v};
    auto& local = map.patch[p];
    local.assign(static_cast<std::size_t>(n_u * n_v), -1);
    for (int side = 0; side < 4; ++side) {
      const PatchSide& s = sides[static_cast<std::size_t>(side)];
      const int m = side_count(side, n_u, n_v);
      for (int k = 0; k < m; ++k) {
        const int ck = s.forward ? k : m - 1 - k;
        local[static_cast<std::size_t>(side_control_point(side, k, n_u, n_v))] = map.curve[s.curve.index()][static_cast<std::size_t>(ck)];
      }
    }
  }
  // Interior control points: with two boundary rows, the ones next to a side of every patch first.
  for (int pass = boundary_rows == 2 ? 0 : 1; pass < 2; ++pass)
    for (std::size_t p = 0; p < input.n_patches(); ++p) {
      const int n_u = map.n_u(p), n_v = map.n_v(p);
      auto next_to_side = [&](int i, int j) { return std::min({i, j, n_u - 1 - i, n_v - 1 - j}) < boundary_rows; };
      for (int i = 1; i + 1 < n_u; ++i)
        for (int j = 1; j + 1 < n_v; ++j)
          if (next_to_side(i, j) == (pass == 0)) map.patch[p][static_cast<std::size_t>(i * n_v + j)] = next++;
    }
  map.n_unknowns = static_cast<std::size_t>(next);
  return map;
}

}  // namespace meshfit
