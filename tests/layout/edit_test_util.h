#pragma once
// Checks shared by the editing tests.

#include <string>

#include <gtest/gtest.h>

#include "layout_test_util.h"
#include "meshfit/layout/detail/edit_routing.h"
#include "meshfit/layout/edit_transaction.h"
#include "meshfit/layout/patch_layout.h"

namespace meshfit::test {

//! The corner's vertex (through the edit code's one accessor of corners).
inline Vertex corner_vertex(const PatchLayout& l, CornerId c) { return detail::corner_point(l, c).vertex; }

//! The distance from p to the nearest point of the curve's path.
inline double distance_to_path(const PatchLayout& layout, CurveId k, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const SurfacePoint& q : layout.curve(k).path) best = std::min(best, (q.position(layout.base()) - p).norm());
  return best;
}

//! The longest edge of the mesh.
inline double longest_edge(const SurfaceMesh& m) {
  double l = 0;
  for (std::size_t e = 0; e < m.n_edges(); ++e) {
    const Halfedge h = m.halfedge(Edge(e));
    l = std::max(l, (m.position(m.to_vertex(h)) - m.position(m.from_vertex(h))).norm());
  }
  return l;
}

//! Runs `edit`, expects EditRefused whose message contains `part`, and the layout as before.
template <class Edit>
void expect_refused(PatchLayout& layout, Edit&& edit, const std::string& part) {
  const PatchLayout before = layout;
  try {
    edit(layout);
    ADD_FAILURE() << "the edit was not refused";
  } catch (const EditRefused& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
  expect_same_layout(layout, before);
}

//! A refusal's message in the user's terms: none of the routing's or the cut's own words.
inline void expect_users_terms(const std::string& message) {
  for (const char* internal : {"no plane reaches", "normal section", "cut:", "inside face"})
    EXPECT_EQ(message.find(internal), std::string::npos) << message;
}

}  // namespace meshfit::test
