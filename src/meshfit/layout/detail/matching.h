#pragma once
// Internal to the layout module: a maximum-cardinality matching of a general graph (Edmonds'
// blossom algorithm), grown from a given matching. The quadrangulation pairs triangle patches with
// it: a triangle left unpaired costs a strip of splits through the quads beyond it, and the
// triangle graph of a layout is not bipartite, so augmenting paths must pass odd cycles.

#include <cstdint>
#include <vector>

namespace meshfit::detail {

//! Enlarges the matching `mate` of the undirected graph `adjacent` to one of maximum cardinality
//! among the vertices not `fixed`: mate[v] is v's partner or -1 (symmetric); each edge is listed at
//! both ends. Augmenting paths (shortest first, by breadth-first search from each free vertex in
//! index order) flip the pairs along them, so pairs not on a path stay. Fixed vertices keep their
//! partners and are on no path. Deterministic: the result depends only on the arguments (and the
//! order of each adjacency list).
//! \pre mate.size() == fixed.size() == adjacent.size(); a fixed vertex's partner is fixed too.
void maximum_matching(const std::vector<std::vector<std::int32_t>>& adjacent, std::vector<std::int32_t>& mate,
                      const std::vector<char>& fixed);

}  // namespace meshfit::detail
