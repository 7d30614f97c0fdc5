#include "support/fit_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

namespace meshfit::test {

MeshTopology mesh_topology(const CheckMesh& mesh) {
  std::vector<int> parent(mesh.points.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v) v = parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    return v;
  };
  std::map<std::pair<int, int>, int> edge_count;
  for (const auto& t : mesh.triangles)
    for (std::size_t k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++edge_count[{std::min(a, b), std::max(a, b)}];
      parent[static_cast<std::size_t>(find(a))] = find(b);
    }
  std::map<int, bool> open;  // per component root: has a boundary edge
  for (const auto& t : mesh.triangles) open.emplace(find(t[0]), false);
  for (const auto& [edge, count] : edge_count)
    if (count == 1) open[find(edge.first)] = true;
  MeshTopology r;
  std::vector<char> used(mesh.points.size(), 0);
  for (const auto& t : mesh.triangles)
    for (const int v : t) used[static_cast<std::size_t>(v)] = 1;
  r.euler_characteristic = static_cast<long long>(std::count(used.begin(), used.end(), 1)) - static_cast<long long>(edge_count.size()) +
                           static_cast<long long>(mesh.triangles.size());
  r.components = open.size();
  for (const auto& [root, is_open] : open) {
    if (!is_open) ++r.closed_components;
    r.has_boundary = r.has_boundary || is_open;
  }
  return r;
}

CadCheck expect_step_matches_fit(const std::filesystem::path& step, const CheckMesh& mesh, std::size_t patches, double deviation_relative) {
  const CadCheck c = check_cad_file(step, mesh);
  SCOPED_TRACE(step.filename().string() + ": " + c.summary());
  EXPECT_TRUE(c.read);
  if (!c.read) return c;
  const MeshTopology topo = mesh_topology(mesh);
  EXPECT_TRUE(c.valid);
  EXPECT_EQ(c.faces, patches);
  // A closed mesh is a closed solid, an open one a shell whose free edges are the mesh boundary.
  EXPECT_EQ(c.solids, topo.closed_components);
  EXPECT_EQ(c.free_edges == 0, !topo.has_boundary) << c.free_edges << " free edges";
  EXPECT_GE(deviation_relative, (1 - projection_agreement) * c.mesh_to_surface_max) << "the report's deviation against the checker's";
  EXPECT_LE(c.seam_gap_max, max_seam_gap) << "limit " << max_seam_gap;
  if (patches > 1) {
    EXPECT_GT(c.seam_samples, 0u);
  }
  return c;
}

}  // namespace meshfit::test
