// Every dev-corpus mesh loads, and its genus and boundary loops agree with a count made here
// straight from the file's faces, with std containers and no meshfit topology code.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include "meshfit/mesh/load_mesh.h"
#include "meshfit/mesh/mesh_info.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

struct Counted {
  std::size_t faces, boundary_loops;
  long genus;
  auto operator<=>(const Counted&) const = default;
};

struct Dsu {
  std::vector<std::size_t> p;
  explicit Dsu(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  std::size_t find(std::size_t x) { return p[x] == x ? x : p[x] = find(p[x]); }
  void unite(std::size_t a, std::size_t b) { p[find(a)] = find(b); }
};

// Components, χ and boundary loops from the raw faces.
std::vector<Counted> count_from_soup(const PolygonSoup& soup) {
  const std::size_t nv = soup.n_vertices();
  Dsu vertex_sets(nv);
  std::map<std::pair<std::int64_t, std::int64_t>, int> edge_faces;
  std::set<std::int64_t> used;
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    const auto face = soup.face(f);
    for (std::size_t i = 0; i < face.size(); ++i) {
      const auto a = face[i], b = face[(i + 1) % face.size()];
      used.insert(a);
      vertex_sets.unite(static_cast<std::size_t>(a), static_cast<std::size_t>(b));
      ++edge_faces[std::minmax(a, b)];
    }
  }
  // Per component: V, E, F, and the boundary edges joined into loops.
  std::map<std::size_t, std::tuple<long, long, long>> vef;
  for (auto v : used) ++std::get<0>(vef[vertex_sets.find(static_cast<std::size_t>(v))]);
  Dsu boundary(nv);
  std::set<std::int64_t> boundary_vertices;
  for (const auto& [e, n] : edge_faces) {
    ++std::get<1>(vef[vertex_sets.find(static_cast<std::size_t>(e.first))]);
    if (n == 1) {
      boundary.unite(static_cast<std::size_t>(e.first), static_cast<std::size_t>(e.second));
      boundary_vertices.insert(e.first);
      boundary_vertices.insert(e.second);
    }
  }
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    // A polygon counts as its triangles: k-2 faces and k-3 inner edges.
    const long k = static_cast<long>(soup.face(f).size());
    auto& c = vef[vertex_sets.find(static_cast<std::size_t>(soup.face(f)[0]))];
    std::get<2>(c) += k - 2;
    std::get<1>(c) += k - 3;
  }
  std::map<std::size_t, std::set<std::size_t>> loops;
  for (auto v : boundary_vertices)
    loops[vertex_sets.find(static_cast<std::size_t>(v))].insert(boundary.find(static_cast<std::size_t>(v)));
  std::vector<Counted> out;
  for (const auto& [root, c] : vef) {
    const auto [v, e, f] = c;
    const long b = static_cast<long>(loops[root].size());
    out.push_back({static_cast<std::size_t>(f), static_cast<std::size_t>(b), (2 - b - (v - e + f)) / 2});
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(CorpusTopology, genus_and_boundary_loops_match_an_independent_count) {
  for (const std::string& name : test::dev_corpus()) {
    SCOPED_TRACE(name);
    const auto path = test::corpus_mesh(name);
    const LoadedMesh loaded = load_mesh_or_throw(path.string());
    // The independent count is only comparable when the builder changed nothing.
    for (const auto& p : loaded.build.problems) ASSERT_EQ(p.action, ProblemAction::noted) << p.message;
    const PolygonSoup soup = read_mesh(path);
    const MeshInfo info = compute_mesh_info(loaded.build.mesh);
    std::vector<Counted> ours;
    for (const auto& c : info.components) ours.push_back({c.faces, c.boundary_loops, c.genus});
    std::sort(ours.begin(), ours.end());
    EXPECT_EQ(ours, count_from_soup(soup));
    EXPECT_GT(info.diagonal, 0);
    EXPECT_GT(info.mean_edge_length, 0);
  }
}

TEST(CorpusTopology, info_command_succeeds_on_every_mesh) {
  for (const std::string& name : test::dev_corpus()) {
    SCOPED_TRACE(name);
    const auto r = test::run_cli({"info", "--json", test::corpus_mesh(name).string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("\"genus\""), std::string::npos);
  }
}

}  // namespace meshfit
