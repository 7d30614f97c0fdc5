#include "meshfit/layout/detail/matching.h"

#include <cstddef>

namespace meshfit::detail {

namespace {

//! The alternating forest of one search from a free root, with blossoms shrunk by relabelling
//! their vertices' base (Edmonds' algorithm in its array form). Between searches every
//! vertex has no parent, is its own base and is not even; a search resets only what it touched.
class BlossomSearch {
 public:
  BlossomSearch(const std::vector<std::vector<std::int32_t>>& adjacent, std::vector<std::int32_t>& mate,
                const std::vector<char>& fixed)
      : adjacent_(adjacent), mate_(mate), fixed_(fixed), parent_(adjacent.size(), -1), base_(adjacent.size()),
        even_(adjacent.size(), 0), path_mark_(adjacent.size(), 0), blossom_mark_(adjacent.size(), 0) {
    for (std::size_t v = 0; v < base_.size(); ++v) base_[v] = static_cast<std::int32_t>(v);
  }

  //! Augments the matching along a shortest augmenting path from the free vertex `root`, if there
  //! is one; returns whether there was.
  bool augment_from(std::int32_t root) {
    const std::int32_t end = find_path(root);
    for (std::int32_t v = end; v >= 0;) {
      const std::int32_t pv = parent_[at(v)], next = mate_[at(pv)];
      mate_[at(v)] = pv;
      mate_[at(pv)] = v;
      v = next;
    }
    for (const std::int32_t v : touched_) parent_[at(v)] = -1, base_[at(v)] = v, even_[at(v)] = 0;
    touched_.clear();
    return end >= 0;
  }

 private:
  static std::size_t at(std::int32_t v) { return static_cast<std::size_t>(v); }

  void make_even(std::int32_t v) {
    even_[at(v)] = 1;
    touched_.push_back(v);
    queue_.push_back(v);
  }

  //! The free end of an augmenting path from root (its edges through parent_ and mate_), or -1.
  std::int32_t find_path(std::int32_t root) {
    queue_.clear();
    make_even(root);
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      const std::int32_t v = queue_[head];
      for (const std::int32_t to : adjacent_[at(v)]) {
        if (fixed_[at(to)] || base_[at(v)] == base_[at(to)] || mate_[at(v)] == to) continue;
        const bool to_even = to == root || (mate_[at(to)] >= 0 && parent_[at(mate_[at(to)])] >= 0);
        if (to_even) {
          shrink_blossom(v, to);
        } else if (parent_[at(to)] < 0) {
          parent_[at(to)] = v;
          touched_.push_back(to);
          if (mate_[at(to)] < 0) return to;
          make_even(mate_[at(to)]);
        }
      }
    }
    return -1;
  }

  //! The base of the blossom closed by the edge between the even vertices a and b: the first
  //! common base on their paths to the root.
  std::int32_t common_base(std::int32_t a, std::int32_t b) {
    ++path_stamp_;
    for (;;) {
      a = base_[at(a)];
      path_mark_[at(a)] = path_stamp_;
      if (mate_[at(a)] < 0) break;
      a = parent_[at(mate_[at(a)])];
    }
    for (;;) {
      b = base_[at(b)];
      if (path_mark_[at(b)] == path_stamp_) return b;
      b = parent_[at(mate_[at(b)])];
    }
  }

  //! Marks the bases on the path from v up to the blossom's base b, pointing the odd vertices'
  //! parents back across the blossom (so that a path through it can be read off parent_ later).
  void mark_path(std::int32_t v, std::int32_t b, std::int32_t child) {
    while (base_[at(v)] != b) {
      blossom_mark_[at(base_[at(v)])] = blossom_mark_[at(base_[at(mate_[at(v)])])] = blossom_stamp_;
      parent_[at(v)] = child;
      child = mate_[at(v)];
      v = parent_[at(mate_[at(v)])];
    }
  }

  void shrink_blossom(std::int32_t v, std::int32_t to) {
    const std::int32_t b = common_base(v, to);
    ++blossom_stamp_;
    mark_path(v, b, to);
    mark_path(to, b, v);
    // Every vertex of the blossom is in the forest, so touched_ holds them all; the odd ones
    // become even (searched from).
    const std::size_t n = touched_.size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::int32_t u = touched_[k];
      if (blossom_mark_[at(base_[at(u)])] != blossom_stamp_) continue;
      base_[at(u)] = b;
      if (!even_[at(u)]) {
        even_[at(u)] = 1;
        queue_.push_back(u);
      }
    }
  }

  const std::vector<std::vector<std::int32_t>>& adjacent_;
  std::vector<std::int32_t>& mate_;
  const std::vector<char>& fixed_;
  std::vector<std::int32_t> parent_, base_;
  std::vector<char> even_;
  std::vector<std::int32_t> path_mark_, blossom_mark_;
  std::int32_t path_stamp_ = 0, blossom_stamp_ = 0;
  std::vector<std::int32_t> queue_, touched_;
};

}  // namespace

void maximum_matching(const std::vector<std::vector<std::int32_t>>& adjacent, std::vector<std::int32_t>& mate,
                      const std::vector<char>& fixed) {
  // A vertex with no augmenting path now has none after later augmentations either (Edmonds), so
  // one search per free vertex suffices.
  BlossomSearch search(adjacent, mate, fixed);
  for (std::size_t v = 0; v < adjacent.size(); ++v)
    if (!fixed[v] && mate[v] < 0 && !adjacent[v].empty()) search.augment_from(static_cast<std::int32_t>(v));
}

}  // namespace meshfit::detail
