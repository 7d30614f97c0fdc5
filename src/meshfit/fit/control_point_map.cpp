#include "meshfit/fit/control_point_map.h"

#include <algorithm>
#include <map>

namespace meshfit {

int side_control_point(int side, int k, int n) {
  switch (side) {
    case 0: return k * n;
    case 1: return (n - 1) * n + k;
    case 2: return (n - 1 - k) * n + (n - 1);
    default: return n - 1 - k;
  }
}

ControlPointMap number_control_points(const FitInput& input, int n, int degree, int boundary_rows) {
  ControlPointMap map;
  map.degree = degree;
  map.n = n;
  map.boundary_rows = boundary_rows;
  std::vector<bool> used(input.n_curves(), false);
  for (const auto& sides : input.patch_sides)
    for (const PatchSide& s : sides) used[s.curve.index()] = true;
  std::int32_t next = 0;
  std::map<std::int32_t, std::int32_t> corner;  // corner vertex -> unknown
  auto corner_unknown = [&](Vertex v) {
    auto [it, inserted] = corner.try_emplace(v.value(), next);
    if (inserted) ++next;
    return it->second;
  };
  map.curve.resize(input.n_curves());
  for (std::size_t c = 0; c < input.n_curves(); ++c) {
    if (!used[c]) continue;
    map.curve[c].assign(static_cast<std::size_t>(n), -1);
    map.curve[c].front() = corner_unknown(input.curve_vertices[c].front());
    map.curve[c].back() = corner_unknown(input.curve_vertices[c].back());
  }
  map.n_corners = static_cast<std::size_t>(next);
  for (std::size_t c = 0; c < input.n_curves(); ++c)
    for (int k = 1; used[c] && k + 1 < n; ++k) map.curve[c][static_cast<std::size_t>(k)] = next++;
  map.patch.resize(input.n_patches());
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    auto& local = map.patch[p];
    local.assign(static_cast<std::size_t>(n * n), -1);
    for (int side = 0; side < 4; ++side) {
      const PatchSide& s = input.patch_sides[p][static_cast<std::size_t>(side)];
      for (int k = 0; k < n; ++k) {
        const int ck = s.forward ? k : n - 1 - k;
        local[static_cast<std::size_t>(side_control_point(side, k, n))] = map.curve[s.curve.index()][static_cast<std::size_t>(ck)];
      }
    }
  }
  // Interior control points: with two boundary rows, the ones next to a side of every patch first.
  auto next_to_side = [&](int i, int j) { return std::min({i, j, n - 1 - i, n - 1 - j}) < boundary_rows; };
  for (int pass = boundary_rows == 2 ? 0 : 1; pass < 2; ++pass)
    for (std::size_t p = 0; p < input.n_patches(); ++p)
      for (int i = 1; i + 1 < n; ++i)
        for (int j = 1; j + 1 < n; ++j)
          if (next_to_side(i, j) == (pass == 0)) map.patch[p][static_cast<std::size_t>(i * n + j)] = next++;
  map.n_unknowns = static_cast<std::size_t>(next);
  return map;
}

}  // namespace meshfit
