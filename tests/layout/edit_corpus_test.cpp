// Edits on segmented dev-corpus meshes: every edit either gives a valid layout covering the mesh or
// is refused with the layout unchanged, never another error; and on targets chosen where the edits
// can succeed, most of them do.

#include <algorithm>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "edit_test_util.h"
#include "meshfit/layout/edit_corner.h"
#include "meshfit/layout/edit_curve.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/load_mesh.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

class EditCorpus : public testing::TestWithParam<std::string> {};

//! Per base-mesh vertex, the patch all its faces in the cut mesh lie in; invalid for a vertex on a
//! curve (faces of two or more patches around it).
std::vector<PatchId> interior_patch(const PatchLayout& layout) {
  const CutLayout cut = layout.cut();
  const std::size_t nv = layout.base().n_vertices();
  std::vector<std::set<std::size_t>> around(nv);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f)
    for (const Vertex v : cut.mesh.vertices(Face(f)))
      if (v.index() < nv) around[v.index()].insert(cut.face_patch[f].index());
  std::vector<PatchId> patch(nv);
  for (std::size_t v = 0; v < nv; ++v)
    if (around[v].size() == 1) patch[v] = PatchId(*around[v].begin());
  return patch;
}

double path_length(const PatchLayout& layout, CurveId k) {
  const auto& path = layout.curve(k).path;
  double l = 0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i].position(layout.base()) - path[i - 1].position(layout.base())).norm();
  return l;
}

//! A re-route target off interior curve k: of the base vertices inside one of its two patches and
//! at least 3 % of its length away from its path, the one nearest the middle of the path: neither
//! an end of the curve nor on it.
std::optional<Vertex> reroute_target(const PatchLayout& layout, const std::vector<PatchId>& patch, CurveId k) {
  const SurfaceMesh& m = layout.base();
  const Curve& c = layout.curve(k);
  const Vec3 middle = c.path[c.path.size() / 2].position(m);
  const double off = 0.03 * path_length(layout, k);
  std::optional<Vertex> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < m.n_vertices(); ++v) {
    if (patch[v] != c.left && patch[v] != c.right) continue;
    const Vec3& p = m.position(Vertex(v));
    const double d = (p - middle).norm();
    if (d < best_d && test::distance_to_path(layout, k, p) >= off) {
      best = Vertex(v);
      best_d = d;
    }
  }
  return best;
}

//! A move target for corner c: the first vertex of one of its curves' paths, within the half of
//! the path next to c.
std::optional<Vertex> move_target(const PatchLayout& layout, CornerId c) {
  for (const Curve& k : layout.curves()) {
    if (!k.alive || (k.start != c && k.end != c)) continue;
    const std::size_t n = k.path.size();
    for (std::size_t i = 1; i < n / 2; ++i) {
      const SurfacePoint& q = k.start == c ? k.path[i] : k.path[n - 1 - i];
      if (q.is_vertex()) return q.vertex;
    }
  }
  return std::nullopt;
}

bool passes_through(const Curve& c, Vertex v) {
  return std::any_of(c.path.begin(), c.path.end(), [&](const SurfacePoint& q) { return q.is_vertex() && q.vertex == v; });
}

TEST_P(EditCorpus, edits_are_valid_or_refused_cleanly_and_most_apply) {
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(GetParam()).string()).build.mesh);
  const RoughLayout rough = segment_layout(mesh).rough;
  PatchLayout layout = rough.layout;
  const SurfaceMesh& m = layout.base();
  // The targets: the rough layout's smoothed curves are the plane sections through their ends and
  // their middle vertex, which reroute_curve and move_corner walk too; a target a little off such a
  // curve's middle, or a corner moved along one of its curves, asks for a plane close to one that
  // stays inside the patches, so the edit can succeed. (Curves that kept their shortest path, and
  // corners on them, may need planes that leave the patches: refused, rightly.)
  const std::set<CurveId> smoothed(rough.report.smoothed_curves.begin(), rough.report.smoothed_curves.end());
  auto is_smoothed = [&](CurveId k) { return layout.curve(k).on_mesh_boundary() || smoothed.contains(k); };
  std::size_t applied = 0, refused = 0;
  auto attempt = [&](auto&& edit) {
    const PatchLayout before = layout;
    try {
      edit(layout);
      ++applied;
      test::expect_valid_cover(layout);
      return true;
    } catch (const EditRefused& e) {
      ++refused;
      std::cout << "  refused: " << e.what() << "\n";
      test::expect_users_terms(e.what());
      test::expect_same_layout(layout, before);
      return false;
    }
  };
  // Re-route four smoothed interior curves, each through a vertex off it: when applied, the curve
  // passes through that vertex.
  std::size_t curves = 0;
  for (std::size_t k = 0; k < layout.curves().size() && curves < 4; ++k) {
    const Curve& c = layout.curves()[k];
    if (!c.alive || c.on_mesh_boundary() || c.path.size() < 6 || !is_smoothed(CurveId(k))) continue;
    const auto target = reroute_target(layout, interior_patch(layout), CurveId(k));
    if (!target) continue;
    const Vec3 p = m.position(*target);
    ASSERT_GT(test::distance_to_path(layout, CurveId(k), p), 0.0);
    if (attempt([&](PatchLayout& l) { reroute_curve(l, CurveId(k), p); })) {
      EXPECT_TRUE(passes_through(layout.curve(CurveId(k)), *target)) << "curve " << k;
    }
    ++curves;
  }
  EXPECT_EQ(curves, 4u) << "every dev-corpus layout has four smoothed interior curves to re-route";
  // Move up to four corners off the mesh boundary whose curves are all smoothed (small layouts
  // have fewer) along one of their curves: when applied, the corner is there.
  std::size_t corners = 0;
  for (std::size_t c = 0; c < layout.corners().size() && corners < 4; ++c) {
    if (!layout.corners()[c].alive || m.is_boundary(test::corner_vertex(layout, CornerId(c)))) continue;
    bool all_smoothed = true;
    for (std::size_t k = 0; k < layout.curves().size(); ++k) {
      const Curve& kk = layout.curves()[k];
      if (kk.alive && (kk.start == CornerId(c) || kk.end == CornerId(c))) all_smoothed = all_smoothed && is_smoothed(CurveId(k));
    }
    const auto to = move_target(layout, CornerId(c));
    if (!all_smoothed || !to || m.is_boundary(*to)) continue;
    CornerMove moved;
    if (attempt([&](PatchLayout& l) { moved = move_corner(l, CornerId(c), m.position(*to)); })) {
      // There, or as near as the layout allows, saying why not there.
      EXPECT_EQ(test::corner_vertex(layout, CornerId(c)), moved.landed.vertex);
      if (moved.exact)
        EXPECT_EQ(moved.landed.vertex, *to);
      else
        EXPECT_FALSE(moved.why_not_exact.empty());
    }
    ++corners;
  }
  const std::size_t attempted = curves + corners;
  EXPECT_GT(2 * applied, attempted) << applied << " of " << attempted << " applied";
  RecordProperty("applied", static_cast<int>(applied));
  RecordProperty("refused", static_cast<int>(refused));
  std::cout << GetParam() << ": " << applied << " edits applied, " << refused << " refused\n";
}

TEST_P(EditCorpus, drags_towards_a_patch_centre_mostly_land) {
  // Given the default segmentation; when up to 8 corners inside the mesh are each dragged 30 % of
  // the way towards the centroid of one of their patches (on the surface), then at least half the
  // moves land (there, or on the way there), each a valid layout, and a refusal
  // says why in the user's terms.
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(test::corpus_mesh(GetParam()).string()).build.mesh);
  const PatchLayout layout = segment_layout(mesh).rough.layout;
  const SurfaceMesh& m = layout.base();
  const CutLayout cut = layout.cut();
  const std::vector<char> all(m.n_faces(), 1);
  std::size_t tried = 0, landed = 0;
  for (std::size_t c = 0; c < layout.corners().size() && tried < 8; ++c) {
    const SurfacePoint here = layout.corners()[c].point;
    if (!layout.corners()[c].alive || !here.is_vertex() || m.is_boundary(here.vertex)) continue;
    PatchId patch;
    for (std::size_t p = 0; p < layout.patches().size() && !patch.valid(); ++p)
      for (const PatchSide& s : layout.patches()[p].sides)
        if (layout.patches()[p].alive && layout.side_start(s) == CornerId(c)) patch = PatchId(p);
    ASSERT_TRUE(patch.valid());
    const Vec3 centroid = cut.patch_centroid(patch);
    const Vec3 from = here.position(m);
    const Vec3 to = *detail::closest_on_faces(m, all, from + 0.3 * (*detail::closest_on_faces(m, all, centroid) - from));
    if (detail::snap_to_mesh(m, to, "target").vertex == here.vertex) continue;  // not a move
    ++tried;
    PatchLayout l = layout;
    try {
      const CornerMove moved = move_corner(l, CornerId(c), to);
      ++landed;
      test::expect_valid_cover(l);
      EXPECT_NE(moved.landed.vertex, here.vertex) << "corner " << c << " did not move";
    } catch (const EditRefused& e) {
      std::cout << "  refused: " << e.what() << "\n";
      test::expect_users_terms(e.what());
    }
  }
  if (GetParam() == "femur.off") {
    // A failing case of the editing work: femur's corners crowd on a coarse part of the mesh (up to
    // ten curves at a corner, patches with no vertex inside), where neither the planes nor paths
    // along mesh edges find room. When a finer routing makes most of these land, this fails: then
    // drop the case.
    EXPECT_LT(2 * landed, tried) << landed << " of " << tried << " landed";
  } else {
    EXPECT_GE(2 * landed, tried) << landed << " of " << tried << " landed";
  }
  std::cout << GetParam() << ": " << landed << " of " << tried << " drags landed\n";
}

INSTANTIATE_TEST_SUITE_P(Corpus, EditCorpus, testing::ValuesIn(test::dev_corpus()), test::CorpusTestName{});

}  // namespace
}  // namespace meshfit
