#include "meshfit/layout/detail/matching.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace meshfit {
namespace {

using Graph = std::vector<std::vector<std::int32_t>>;

Graph graph_of(int n, const std::vector<std::pair<int, int>>& edges) {
  Graph g(static_cast<std::size_t>(n));
  for (const auto& [a, b] : edges) {
    g[static_cast<std::size_t>(a)].push_back(b);
    g[static_cast<std::size_t>(b)].push_back(a);
  }
  return g;
}

//! Pairs in `mate`, after checking that it is a matching of g: symmetric, and each pair an edge.
int pairs_of(const Graph& g, const std::vector<std::int32_t>& mate) {
  int pairs = 0;
  for (std::size_t v = 0; v < g.size(); ++v) {
    const std::int32_t w = mate[v];
    if (w < 0) continue;
    EXPECT_EQ(mate[static_cast<std::size_t>(w)], static_cast<std::int32_t>(v));
    const auto& nb = g[v];
    EXPECT_NE(std::find(nb.begin(), nb.end(), w), nb.end()) << v << " is matched to " << w << ", not a neighbour";
    if (w > static_cast<std::int32_t>(v)) ++pairs;
  }
  return pairs;
}

//! The largest matching among the vertices of `free_mask`, by exhaustive search (small graphs).
int brute_force(const Graph& g, std::uint32_t free_mask, std::vector<int>& memo) {
  if (free_mask == 0) return 0;
  int& best = memo[free_mask];
  if (best >= 0) return best;
  int v = 0;
  while (!(free_mask >> v & 1u)) ++v;
  const std::uint32_t rest = free_mask & ~(1u << v);
  best = brute_force(g, rest, memo);  // v unmatched
  for (const std::int32_t w : g[static_cast<std::size_t>(v)])
    if (rest >> w & 1u) best = std::max(best, 1 + brute_force(g, rest & ~(1u << w), memo));
  return best;
}

}  // namespace

TEST(MaximumMatching, finds_the_augmenting_path_around_odd_cycles) {
  // Given two 5-cycles 0-1-2-3-4-0 and 5-6-7-8-9-5 joined by the edge 1-6, with the pairs (1,2),
  // (3,4), (6,7), (8,9) and the vertices 0 and 5 free:
  const Graph g = graph_of(10, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 0}, {5, 6}, {6, 7}, {7, 8}, {8, 9}, {9, 5}, {1, 6}});
  std::vector<std::int32_t> mate = {-1, 2, 1, 4, 3, -1, 7, 6, 9, 8};
  // When the matching is enlarged,
  detail::maximum_matching(g, mate, std::vector<char>(10, 0));
  // Then every vertex is paired. The only augmenting path, 0-4-3-2-1-6-7-8-9-5, leaves each cycle
  // the long way round: a search that marks each vertex once, as the quadrangulation's did, reaches
  // 1 straight from 0 (or 6 from 5) and cannot go on from there.
  EXPECT_EQ(pairs_of(g, mate), 5);
  EXPECT_EQ(mate[1], 6);
  EXPECT_EQ(mate[0], 4);
  EXPECT_EQ(mate[5], 9);
}

TEST(MaximumMatching, reaches_the_largest_matching_on_random_graphs) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 400; ++trial) {
    // Given a random graph of up to 14 vertices and a random greedy matching to start from,
    const int n = 2 + static_cast<int>(rng() % 13);
    const double density = 0.1 + 0.5 * static_cast<double>(rng() % 100) / 100.0;
    std::vector<std::pair<int, int>> edges;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if (static_cast<double>(rng() % 1000) < 1000 * density) edges.emplace_back(a, b);
    std::shuffle(edges.begin(), edges.end(), rng);
    const Graph g = graph_of(n, edges);
    std::vector<std::int32_t> mate(static_cast<std::size_t>(n), -1);
    std::vector<char> fixed(static_cast<std::size_t>(n), 0);
    int fixed_pairs = 0;
    for (const auto& [a, b] : edges)
      if (mate[static_cast<std::size_t>(a)] < 0 && mate[static_cast<std::size_t>(b)] < 0 && rng() % 2) {
        mate[static_cast<std::size_t>(a)] = b, mate[static_cast<std::size_t>(b)] = a;
        // and some of its pairs fixed,
        if (rng() % 4 == 0) fixed[static_cast<std::size_t>(a)] = fixed[static_cast<std::size_t>(b)] = 1, ++fixed_pairs;
      }
    const std::vector<std::int32_t> start = mate;
    // When the matching is enlarged,
    detail::maximum_matching(g, mate, fixed);
    // Then it has as many pairs as the largest matching of the vertices not fixed, plus the fixed pairs,
    std::uint32_t free_mask = 0;
    for (int v = 0; v < n; ++v)
      if (!fixed[static_cast<std::size_t>(v)]) free_mask |= 1u << v;
    std::vector<int> memo(std::size_t{1} << n, -1);
    SCOPED_TRACE(trial);
    EXPECT_EQ(pairs_of(g, mate), brute_force(g, free_mask, memo) + fixed_pairs);
    // the fixed pairs are as they were, and every vertex matched at the start still is.
    for (std::size_t v = 0; v < mate.size(); ++v) {
      if (fixed[v]) {
        EXPECT_EQ(mate[v], start[v]);
      }
      if (start[v] >= 0) {
        EXPECT_GE(mate[v], 0);
      }
    }
    // The same arguments give the same matching.
    std::vector<std::int32_t> again = start;
    detail::maximum_matching(g, again, fixed);
    EXPECT_EQ(again, mate);
  }
}

}  // namespace meshfit
