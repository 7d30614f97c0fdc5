#include <algorithm>
#include <map>
#include <string>

#include "meshfit/core/error.h"
#include "meshfit/layout/detail/curve_cut.h"
#include "meshfit/layout/patch_layout.h"

namespace meshfit {
namespace {

using detail::find_halfedge;
using detail::format_position;

std::string str(std::int64_t v) { return std::to_string(v); }
template <class Tag>
std::string str(Id<Tag> id) {
  return std::to_string(id.value());
}

std::string describe(const SurfaceMesh& mesh, const SurfacePoint& p) {
  if (p.is_vertex()) return "vertex " + str(p.vertex);
  return "a point on the edge " + str(mesh.from_vertex(p.halfedge)) + "-" + str(mesh.to_vertex(p.halfedge));
}

class Checker {
 public:
  Checker(const PatchLayout& layout, const CutLayout* cut) : L_(layout), given_cut_(cut) {}

  std::vector<LayoutViolation> run() {
    if (!L_.base_ptr()) {
      add("the layout has no base mesh");
      return std::move(out_);
    }
    check_corners();
    check_curves();
    check_patches();
    check_wings();
    if (paths_ok_) check_cut();
    return std::move(out_);
  }

 private:
  const PatchLayout& L_;
  const CutLayout* given_cut_;
  std::vector<LayoutViolation> out_;
  bool paths_ok_ = true;
  std::vector<char> patch_sides_ok_;  // per patch: its sides name live curves

  void add(std::string message) { out_.push_back({std::move(message)}); }

  const SurfaceMesh& base() const { return L_.base(); }
  bool corner_ok(CornerId c) const { return c.valid() && c.index() < L_.corners().size() && L_.corner(c).alive; }
  bool curve_ok(CurveId k) const { return k.valid() && k.index() < L_.curves().size() && L_.curve(k).alive; }
  bool patch_ok(PatchId p) const { return p.valid() && p.index() < L_.patches().size() && L_.patch(p).alive; }
  template <class Tag>
  static std::string why_bad(Id<Tag> id, std::size_t n) {
    if (!id.valid()) return "is missing";
    if (id.index() >= n) return "is out of range (" + std::to_string(n) + " ids)";
    return "is dead";
  }

  // --- corners: on mesh vertices or inside edges, distinct (as the cut places them), each the end of some curve
  void check_corners() {
    std::vector<std::int32_t> corner_at(base().n_vertices(), -1);
    std::map<std::pair<std::int32_t, double>, std::int32_t> corner_on_edge;  // (edge, canonical t) -> corner
    for (std::size_t i = 0; i < L_.corners().size(); ++i) {
      const LayoutCorner& c = L_.corners()[i];
      if (!c.alive) continue;
      if (const std::string why = detail::point_problem(base(), c.point); !why.empty()) {
        add("corner " + str(i) + " " + why);
        continue;
      }
      const SurfacePoint p = snap_point(base(), c.point, CutOptions{}.snap_fraction);
      std::int32_t& other = p.is_vertex() ? corner_at[p.vertex.index()]
                                          : corner_on_edge.try_emplace({base().edge(p.halfedge).value(), p.t}, -1).first->second;
      if (other >= 0) add("corners " + str(other) + " and " + str(i) + " are both at " + describe(base(), p));
      else other = static_cast<std::int32_t>(i);
    }
    std::vector<char> used(L_.corners().size(), 0);
    for (const Curve& k : L_.curves()) {
      if (!k.alive) continue;
      for (CornerId c : {k.start, k.end})
        if (c.valid() && c.index() < used.size()) used[c.index()] = 1;
    }
    for (std::size_t i = 0; i < L_.corners().size(); ++i)
      if (L_.corners()[i].alive && !used[i]) add("corner " + str(i) + " is the end of no curve");
  }

  // --- curves: ends at live corners, paths from corner to corner, simple, patches on their sides
  void check_curves() {
    std::vector<std::int32_t> visited(base().n_vertices(), -1);
    std::vector<std::pair<std::int32_t, double>> edge_points;
    std::vector<Face> fa, fb;
    for (std::size_t ki = 0; ki < L_.curves().size(); ++ki) {
      const Curve& k = L_.curves()[ki];
      if (!k.alive) continue;
      const std::string name = "curve " + str(ki);
      bool ends_ok = true;
      for (const auto& [c, role] : {std::pair{k.start, "start"}, std::pair{k.end, "end"}}) {
        if (!corner_ok(c)) {
          add(c.valid() ? name + ": its " + role + " corner " + str(c) + " " + why_bad(c, L_.corners().size())
                        : name + " has no " + role + " corner");
          ends_ok = false;
        }
      }
      if (ends_ok && k.start == k.end) add(name + " starts and ends at the same corner " + str(k.start));
      // Patches on its sides.
      if (!k.left.valid()) add(name + " has no left patch (every curve has a patch on its left)");
      else if (!patch_ok(k.left)) add(name + ": its left patch " + str(k.left) + " " + why_bad(k.left, L_.patches().size()));
      if (k.right.valid() && !patch_ok(k.right))
        add(name + ": its right patch " + str(k.right) + " " + why_bad(k.right, L_.patches().size()));
      if (k.left.valid() && k.left == k.right) add(name + " has patch " + str(k.left) + " on both sides");
      // The path.
      if (const std::string why = detail::path_problem(base(), k.path); !why.empty()) {
        add(name + ": " + why);
        paths_ok_ = false;
        continue;
      }
      if (k.path.size() < 2) {
        add(name + ": its path has " + str(static_cast<std::int64_t>(k.path.size())) + " points (needs at least 2)");
        continue;
      }
      const SurfacePoint &first = k.path.front(), &last = k.path.back();
      if (corner_ok(k.start) && !same_point(base(), first, L_.corner(k.start).point))
        add(name + ": its path starts at " + describe(base(), first) + ", not at its start corner " + str(k.start) + " (" +
            describe(base(), L_.corner(k.start).point) + ")");
      if (corner_ok(k.end) && !same_point(base(), last, L_.corner(k.end).point))
        add(name + ": its path ends at " + describe(base(), last) + ", not at its end corner " + str(k.end) + " (" +
            describe(base(), L_.corner(k.end).point) + ")");
      edge_points.clear();
      bool simple = true;
      for (std::size_t i = 0; i < k.path.size(); ++i) {
        const SurfacePoint& p = k.path[i];
        if (p.is_vertex()) {
          if (visited[p.vertex.index()] == static_cast<std::int32_t>(ki)) simple = false;
          visited[p.vertex.index()] = static_cast<std::int32_t>(ki);
        } else {
          const Edge e = base().edge(p.halfedge);
          edge_points.emplace_back(e.value(), base().halfedge(e) == p.halfedge ? p.t : 1 - p.t);
        }
        if (i + 1 == k.path.size()) continue;
        faces_containing(base(), p, fa);
        faces_containing(base(), k.path[i + 1], fb);
        const bool share = std::any_of(fa.begin(), fa.end(), [&](Face f) { return std::find(fb.begin(), fb.end(), f) != fb.end(); });
        if (!share) {
          add(name + ": its path points " + str(static_cast<std::int64_t>(i)) + " and " + str(static_cast<std::int64_t>(i + 1)) +
              " share no face of the mesh");
          paths_ok_ = false;
        }
      }
      std::sort(edge_points.begin(), edge_points.end());
      if (std::adjacent_find(edge_points.begin(), edge_points.end()) != edge_points.end()) simple = false;
      if (!simple) add(name + ": its path visits a point twice (it is not simple)");
    }
  }

  // --- patches: 3 or 4 sides meeting at corners, each side's curve knows the patch
  void check_patches() {
    const std::size_t n_curves = L_.curves().size();
    std::vector<std::vector<PatchId>> forward_users(n_curves), backward_users(n_curves);
    patch_sides_ok_.assign(L_.patches().size(), 0);
    for (std::size_t pi = 0; pi < L_.patches().size(); ++pi) {
      const Patch& p = L_.patches()[pi];
      if (!p.alive) continue;
      const std::string name = "patch " + str(pi);
      const std::size_t n = p.sides.size();
      if (n != 3 && n != 4) add(name + " has " + str(static_cast<std::int64_t>(n)) + " sides (a patch needs 3 or 4)");
      bool sides_ok = n > 0;
      for (std::size_t i = 0; i < n; ++i) {
        const PatchSide& s = p.sides[i];
        if (!curve_ok(s.curve)) {
          add(name + ": side " + str(static_cast<std::int64_t>(i)) +
              (s.curve.valid() ? " names curve " + str(s.curve) + ", which " + why_bad(s.curve, n_curves) : " names no curve"));
          sides_ok = false;
          continue;
        }
        (s.forward ? forward_users : backward_users)[s.curve.index()].push_back(PatchId(pi));
        const Curve& k = L_.curve(s.curve);
        const PatchId expect = s.forward ? k.left : k.right;
        if (expect != PatchId(pi))
          add(name + " walks curve " + str(s.curve) + (s.forward ? " forward" : " backward") + ", so it must be the curve's " +
              (s.forward ? "left" : "right") + " patch, but curve " + str(s.curve) + "'s " + (s.forward ? "left" : "right") +
              " patch is " + (expect.valid() ? str(expect) : std::string("none")));
        for (std::size_t j = 0; j < i; ++j)
          if (p.sides[j].curve == s.curve) add(name + " uses curve " + str(s.curve) + " twice");
      }
      if (!sides_ok) continue;
      bool corners_ok = true;
      for (std::size_t i = 0; i < n; ++i) {
        const PatchSide &s = p.sides[i], &t = p.sides[(i + 1) % n];
        if (L_.side_end(s) != L_.side_start(t)) {
          add(name + ": side " + str(static_cast<std::int64_t>(i)) + " (curve " + str(s.curve) + ") ends at corner " +
              str(L_.side_end(s)) + " but side " + str(static_cast<std::int64_t>((i + 1) % n)) + " (curve " + str(t.curve) +
              ") starts at corner " + str(L_.side_start(t)) + ": consecutive sides must meet");
          corners_ok = false;
        }
        for (std::size_t j = 0; j < i; ++j)
          if (L_.side_start(p.sides[j]) == L_.side_start(s) && p.sides[j].curve != s.curve)
            add(name + " passes corner " + str(L_.side_start(s)) + " twice");
      }
      patch_sides_ok_[pi] = corners_ok;
    }
    for (std::size_t ki = 0; ki < n_curves; ++ki) {
      const Curve& k = L_.curves()[ki];
      if (!k.alive) continue;
      auto list = [](const std::vector<PatchId>& ps) {
        std::string s;
        for (std::size_t i = 0; i < ps.size(); ++i) s += (i == 0 ? "" : i + 1 == ps.size() ? " and " : ", ") + str(ps[i]);
        return s;
      };
      const auto &fw = forward_users[ki], &bw = backward_users[ki];
      if (fw.empty()) add("curve " + str(ki) + " is the forward side of no patch (every curve needs a patch on its left)");
      if (fw.size() > 1) add("curve " + str(ki) + " is the forward side of patches " + list(fw));
      if (bw.size() > 1) add("curve " + str(ki) + " is the backward side of patches " + list(bw));
      if (bw.empty() && k.right.valid() && patch_ok(k.right))
        add("curve " + str(ki) + ": its right patch " + str(k.right) + " does not list it as a backward side");
    }
  }

  // --- winged edge: the neighbours of each curve around its patches
  void check_wings() {
    struct Wings {
      CurveId left_prev, left_next, right_prev, right_next;
      PatchId left_patch, right_patch;
    };
    std::vector<Wings> expect(L_.curves().size());
    for (std::size_t pi = 0; pi < L_.patches().size(); ++pi) {
      const Patch& p = L_.patches()[pi];
      if (!p.alive) continue;
      const std::size_t n = p.sides.size();
      for (std::size_t i = 0; i < n; ++i) {
        const PatchSide& s = p.sides[i];
        if (!curve_ok(s.curve)) continue;
        Wings& w = expect[s.curve.index()];
        const CurveId prev = p.sides[(i + n - 1) % n].curve, next = p.sides[(i + 1) % n].curve;
        if (s.forward) {
          w.left_prev = prev, w.left_next = next, w.left_patch = PatchId(pi);
        } else {
          w.right_prev = prev, w.right_next = next, w.right_patch = PatchId(pi);
        }
      }
    }
    for (std::size_t ki = 0; ki < L_.curves().size(); ++ki) {
      const Curve& k = L_.curves()[ki];
      if (!k.alive) continue;
      const Wings& w = expect[ki];
      auto compare = [&](CurveId have, CurveId want, const char* field, PatchId around, const char* which) {
        if (have == want) return;
        std::string m = "curve " + str(ki) + ": " + field + " is " + (have.valid() ? "curve " + str(have) : std::string("none"));
        if (around.valid())
          m += " but in patch " + str(around) + "'s sides the curve " + which + " it is " +
               (want.valid() ? "curve " + str(want) : std::string("none"));
        else
          m += " but no patch has the curve on that side";
        add(m + " (winged-edge pointers disagree with the patches)");
      };
      compare(k.left_prev, w.left_prev, "left_prev", w.left_patch, "before");
      compare(k.left_next, w.left_next, "left_next", w.left_patch, "after");
      compare(k.right_prev, w.right_prev, "right_prev", w.right_patch, "before");
      compare(k.right_next, w.right_next, "right_next", w.right_patch, "after");
    }
  }

  // --- the cut mesh: chains disjoint, boundary, every face in one patch, patches are disks
  void check_cut() {
    CutResult own;
    const SurfaceMesh* mp = nullptr;
    const std::vector<std::vector<Vertex>>* chains = nullptr;
    if (given_cut_) {
      mp = &given_cut_->mesh;
      chains = &given_cut_->curve_vertices;
      if (chains->size() != L_.curves().size() || given_cut_->face_patch.size() != mp->n_faces()) {
        add("the given cut mesh does not belong to this layout (its curve or face counts differ)");
        return;
      }
    } else {
      try {
        own = detail::cut_along_curves(L_);
      } catch (const Error& e) {
        add(e.what());
        return;
      }
      mp = &own.mesh;
      chains = &own.curves;
    }
    const SurfaceMesh& m = *mp;
    auto at = [&](Vertex v) { return format_position(m.position(v)); };
    auto edge_text = [&](Vertex u, Vertex v) { return "the edge from " + at(u) + " to " + at(v); };

    // 1. Chains: simple, joined by edges, disjoint except at corners; boundary curves on the boundary.
    std::vector<std::int32_t> corner_at(m.n_vertices(), -1), touched(m.n_vertices(), -1), visited(m.n_vertices(), -1);
    // A corner's cut-mesh vertex is where its curves' chains end (its own index for a vertex).
    std::vector<std::int32_t> cut_vertex_of(L_.corners().size(), -1);
    for (std::size_t i = 0; i < L_.corners().size(); ++i)
      if (L_.corners()[i].alive && L_.corners()[i].point.is_vertex() && L_.corners()[i].point.vertex.index() < m.n_vertices())
        cut_vertex_of[i] = L_.corners()[i].point.vertex.value();
    for (std::size_t ki = 0; ki < L_.curves().size(); ++ki) {
      const Curve& k = L_.curves()[ki];
      const auto& chain = (*chains)[ki];
      if (!k.alive || chain.size() < 2) continue;
      for (const auto& [c, v] : {std::pair{k.start, chain.front()}, std::pair{k.end, chain.back()}}) {
        if (!corner_ok(c)) continue;
        std::int32_t& have = cut_vertex_of[c.index()];
        if (have >= 0 && have != v.value())
          add("curve " + str(ki) + " ends at " + at(v) + " in the cut mesh, but its corner " + str(c) + " is at " + at(Vertex(have)));
        else have = v.value();
      }
    }
    for (std::size_t i = 0; i < L_.corners().size(); ++i)
      if (cut_vertex_of[i] >= 0) corner_at[static_cast<std::size_t>(cut_vertex_of[i])] = static_cast<std::int32_t>(i);
    std::vector<std::int32_t> edge_owner(m.n_edges(), -1);
    bool chains_ok = true;
    for (std::size_t ki = 0; ki < L_.curves().size(); ++ki) {
      const Curve& k = L_.curves()[ki];
      if (!k.alive) continue;
      const auto id = static_cast<std::int32_t>(ki);
      const std::string name = "curve " + str(ki);
      const auto& chain = (*chains)[ki];
      if (chain.size() < 2) {
        add(name + ": its chain in the cut mesh has " + str(static_cast<std::int64_t>(chain.size())) +
            " vertices (the path collapsed)");
        chains_ok = false;
        continue;
      }
      bool reported_boundary = false;
      for (std::size_t i = 0; i < chain.size(); ++i) {
        const Vertex v = chain[i];
        if (visited[v.index()] == id) {
          add(name + " passes " + at(v) + " twice in the cut mesh (it is not simple)");
          chains_ok = false;
        }
        visited[v.index()] = id;
        if (i > 0 && i + 1 < chain.size()) {
          if (corner_at[v.index()] >= 0) {
            add(name + " passes through corner " + str(corner_at[v.index()]) + " at " + at(v) + " (curves meet only at their ends)");
            chains_ok = false;
          }
          if (touched[v.index()] >= 0 && touched[v.index()] != id) {
            add("curves " + str(touched[v.index()]) + " and " + str(ki) + " meet at " + at(v) + ", away from a shared corner");
            chains_ok = false;
          }
          touched[v.index()] = id;
        }
        if (i + 1 == chain.size()) continue;
        const Vertex w = chain[i + 1];
        const Halfedge uv = find_halfedge(m, v, w), vu = find_halfedge(m, w, v);
        if (!uv.valid() && !vu.valid()) {
          add(name + " is crossed by another curve between " + at(v) + " and " + at(w) +
              " (its cut-mesh vertices " + str(v) + " and " + str(w) + " are not joined by an edge)");
          chains_ok = false;
          continue;
        }
        const Edge e = m.edge(uv.valid() ? uv : vu);
        std::int32_t& owner = edge_owner[e.index()];
        if (owner >= 0 && owner != id) {
          add("curves " + str(owner) + " and " + str(ki) + " share " + edge_text(v, w));
          chains_ok = false;
        }
        owner = id;
        if (reported_boundary) continue;
        if (!k.right.valid()) {
          if (uv.valid() && vu.valid()) {
            add(name + " has no right patch, so it must lie on the mesh boundary, but " + edge_text(v, w) +
                " is inside the mesh");
            reported_boundary = true;
          } else if (!uv.valid()) {
            add(name + " runs along the mesh boundary with the mesh on its right; boundary curves have the mesh on their left");
            reported_boundary = true;
          }
        } else if (!uv.valid() || !vu.valid()) {
          add(name + " has right patch " + str(k.right) + " but runs along the mesh boundary at " + edge_text(v, w));
          reported_boundary = true;
        }
      }
    }
    {
      std::size_t uncovered = 0;
      Halfedge first;
      for (std::size_t e = 0; e < m.n_edges(); ++e) {
        if (!m.is_boundary(Edge(e)) || edge_owner[e] >= 0) continue;
        if (uncovered++ == 0) first = m.halfedge(Edge(e));
      }
      if (uncovered > 0)
        add(str(static_cast<std::int64_t>(uncovered)) + " mesh-boundary edges lie on no curve, the first is " +
            edge_text(m.from_vertex(first), m.to_vertex(first)) +
            " (patches must reach the mesh boundary with boundary curves)");
    }

    // 2. Regions: faces connected across edges that are on no curve.
    const std::size_t n_faces = m.n_faces();
    std::vector<std::int32_t> region(n_faces, -1);
    std::vector<std::int32_t> region_first;  // a face of each region
    std::vector<std::int32_t> queue;
    queue.reserve(n_faces);
    for (std::size_t f0 = 0; f0 < n_faces; ++f0) {
      if (region[f0] >= 0) continue;
      const auto r = static_cast<std::int32_t>(region_first.size());
      region_first.push_back(static_cast<std::int32_t>(f0));
      queue.assign(1, static_cast<std::int32_t>(f0));
      region[f0] = r;
      for (std::size_t head = 0; head < queue.size(); ++head) {
        const Face f(queue[head]);
        for (int i = 0; i < 3; ++i) {
          const Halfedge h = m.halfedge(f, i);
          if (m.is_boundary(h) || edge_owner[m.edge(h).index()] >= 0) continue;
          const Face g = m.face(m.opposite(h));
          if (region[g.index()] >= 0) continue;
          region[g.index()] = r;
          queue.push_back(g.value());
        }
      }
    }
    auto region_text = [&](std::int32_t r) {
      const Face f(region_first[static_cast<std::size_t>(r)]);
      return "the faces around " + format_position(m.centroid(f));
    };

    // 3. Each patch's sides enclose one region, on their inner side (counter-clockwise order).
    //    The inner side of a forward side is the curve's left, of a backward side its right.
    std::vector<std::vector<PatchId>> claims(region_first.size());
    for (std::size_t pi = 0; pi < L_.patches().size(); ++pi) {
      const Patch& p = L_.patches()[pi];
      if (!p.alive || !patch_sides_ok_[pi]) continue;
      const std::string name = "patch " + str(pi);
      std::vector<std::int32_t> inner, outer;
      bool complete = true;
      for (const PatchSide& s : p.sides) {
        const auto& chain = (*chains)[s.curve.index()];
        if (chain.size() < 2) {
          complete = false;
          break;
        }
        const Halfedge uv = find_halfedge(m, chain[0], chain[1]), vu = find_halfedge(m, chain[1], chain[0]);
        const Halfedge in = s.forward ? uv : vu, out = s.forward ? vu : uv;
        inner.push_back(in.valid() ? region[m.face(in).index()] : -1);
        outer.push_back(out.valid() ? region[m.face(out).index()] : -1);
      }
      if (!complete) continue;
      auto all_same = [](const std::vector<std::int32_t>& v) {
        return v[0] >= 0 && std::all_of(v.begin(), v.end(), [&](std::int32_t r) { return r == v[0]; });
      };
      if (all_same(inner)) {
        claims[static_cast<std::size_t>(inner[0])].push_back(PatchId(pi));
        continue;
      }
      patch_sides_ok_[pi] = 0;
      if (all_same(outer)) {
        add(name + ": its sides are listed clockwise: the area they enclose lies on the right of its forward sides and "
                   "on the left of its backward ones (sides must be counter-clockwise)");
        continue;
      }
      std::string m_text = name + ": its sides do not enclose one area:";
      for (std::size_t i = 0; i < inner.size(); ++i) {
        const PatchSide& s = p.sides[i];
        m_text += " side " + str(static_cast<std::int64_t>(i)) + " (curve " + str(s.curve) + (s.forward ? " forward" : " backward") +
                  ") has " + (inner[i] >= 0 ? region_text(inner[i]) : std::string("the outside of the mesh")) + " on its inner side;";
      }
      m_text.pop_back();
      add(m_text);
    }

    // 4. Every face in exactly one patch.
    std::vector<PatchId> label(n_faces);
    {
      std::vector<std::int32_t> region_size(region_first.size(), 0);
      for (std::size_t f = 0; f < n_faces; ++f) ++region_size[static_cast<std::size_t>(region[f])];
      for (std::size_t r = 0; r < claims.size(); ++r) {
        if (claims[r].size() == 1) continue;
        if (claims[r].empty()) {
          add(str(region_size[r]) + " faces of the cut mesh, " + region_text(static_cast<std::int32_t>(r)) + " (base face " +
              str(given_cut_ ? given_cut_->face_origin.at(static_cast<std::size_t>(region_first[r])) : own.face_origin[static_cast<std::size_t>(region_first[r])]) +
              "), are in no patch");
        } else {
          std::string list;
          for (PatchId p : claims[r]) list += (list.empty() ? "" : " and ") + str(p);
          add("patches " + list + " all enclose " + region_text(static_cast<std::int32_t>(r)));
        }
      }
      for (std::size_t f = 0; f < n_faces; ++f) {
        const auto& c = claims[static_cast<std::size_t>(region[f])];
        if (c.size() == 1) label[f] = c[0];
      }
    }
    if (given_cut_) {
      std::size_t wrong = 0;
      std::string first;
      for (std::size_t f = 0; f < n_faces; ++f) {
        const PatchId have = given_cut_->face_patch[f];
        if (have == label[f] || !label[f].valid()) continue;
        if (wrong++ == 0)
          first = "face " + str(static_cast<std::int64_t>(f)) + " is in patch " + str(have) + " but lies in the area enclosed by patch " +
                  str(label[f]);
      }
      if (wrong > 0) add("the cut assigns " + str(static_cast<std::int64_t>(wrong)) + " faces to the wrong patch, e.g. " + first);
    }
    if (!chains_ok) return;  // the disk test below assumes disjoint simple chains

    // 5. Each patch is a disk whose one boundary loop is the loop of its sides.
    std::vector<std::vector<std::int32_t>> patch_faces(L_.patches().size());
    for (std::size_t f = 0; f < n_faces; ++f)
      if (label[f].valid()) patch_faces[label[f].index()].push_back(static_cast<std::int32_t>(f));
    std::vector<std::int32_t> vertex_mark(m.n_vertices(), -1);
    std::vector<char> reached(n_faces, 0);
    for (std::size_t pi = 0; pi < L_.patches().size(); ++pi) {
      if (!L_.patches()[pi].alive || !patch_sides_ok_[pi] || patch_faces[pi].empty()) continue;
      const PatchId p(pi);
      const std::string name = "patch " + str(pi);
      const auto& faces = patch_faces[pi];
      auto in_patch = [&](Halfedge h) { return h.valid() && label[m.face(h).index()] == p; };
      // Connected.
      queue.assign(1, faces[0]);
      reached[static_cast<std::size_t>(faces[0])] = 1;
      for (std::size_t head = 0; head < queue.size(); ++head)
        for (int i = 0; i < 3; ++i) {
          const Halfedge o = m.opposite(m.halfedge(Face(queue[head]), i));
          if (!in_patch(o) || reached[m.face(o).index()]) continue;
          reached[m.face(o).index()] = 1;
          queue.push_back(m.face(o).value());
        }
      if (queue.size() != faces.size()) add(name + ": its faces are not edge-connected");
      for (std::int32_t f : queue) reached[static_cast<std::size_t>(f)] = 0;
      // Euler characteristic and boundary halfedges.
      std::int64_t n_v = 0, n_boundary = 0, n_interior_halfedges = 0;
      for (std::int32_t fi : faces) {
        const Face f(fi);
        for (int i = 0; i < 3; ++i) {
          const Halfedge h = m.halfedge(f, i);
          const Vertex v = m.from_vertex(h);
          if (vertex_mark[v.index()] != static_cast<std::int32_t>(pi)) {
            vertex_mark[v.index()] = static_cast<std::int32_t>(pi);
            ++n_v;
          }
          (in_patch(m.opposite(h)) ? n_interior_halfedges : n_boundary) += 1;
        }
      }
      const std::int64_t chi = n_v - (n_boundary + n_interior_halfedges / 2) + static_cast<std::int64_t>(faces.size());
      if (chi != 1) add(name + " is not a disk: V - E + F = " + str(chi) + " over its faces (a disk has 1)");
      // The boundary is the loop of the sides: every side edge has the patch inside, and there are no others.
      std::int64_t n_side_edges = 0;
      bool sides_match = true;
      for (std::size_t i = 0; i < L_.patches()[pi].sides.size() && sides_match; ++i) {
        const PatchSide& s = L_.patches()[pi].sides[i];
        const auto& chain = (*chains)[s.curve.index()];
        for (std::size_t j = 0; j + 1 < chain.size(); ++j) {
          ++n_side_edges;
          const Vertex a = s.forward ? chain[j] : chain[j + 1], b = s.forward ? chain[j + 1] : chain[j];
          const Halfedge h = find_halfedge(m, a, b);
          if (!in_patch(h) || (h.valid() && in_patch(m.opposite(h)))) {
            add(name + ": side " + str(static_cast<std::int64_t>(i)) + " (curve " + str(s.curve) + "): " + edge_text(a, b) +
                " is not on the patch's boundary with the patch on its inner side");
            sides_match = false;
            break;
          }
        }
      }
      if (sides_match && n_side_edges != n_boundary)
        add(name + ": its boundary has " + str(n_boundary) + " edges but its sides have " + str(n_side_edges) +
            " (the boundary is not exactly the loop of its sides)");
    }
  }
};

}  // namespace

std::vector<LayoutViolation> validate_layout(const PatchLayout& layout, const CutLayout* cut) { return Checker(layout, cut).run(); }

void validate_layout_or_throw(const PatchLayout& layout, const CutLayout* cut) {
  const auto violations = validate_layout(layout, cut);
  if (violations.empty()) return;
  std::string message = "invalid layout (" + std::to_string(violations.size()) + " problem" + (violations.size() == 1 ? "" : "s") + "):";
  for (const auto& v : violations) message += "\n  - " + v.message;
  throw TopologyError(message);
}

}  // namespace meshfit
