#include "meshfit/fit/fit_input.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "meshfit/core/error.h"

namespace meshfit {

std::vector<Vertex> side_vertices(const FitInput& input, std::size_t p, int k) {
  const PatchSide& s = input.patch_sides[p][static_cast<std::size_t>(k)];
  std::vector<Vertex> chain = input.curve_vertices[s.curve.index()];
  if (!s.forward) std::reverse(chain.begin(), chain.end());
  return chain;
}

namespace {

[[noreturn]] void fail(const std::string& msg) { throw InvalidInputError("fit input: " + msg); }

bool joined_by_edge(const SurfaceMesh& mesh, Vertex a, Vertex b) {
  bool found = false;
  mesh.for_each_outgoing(a, [&](Halfedge h) {
    if (mesh.to_vertex(h) == b) found = true;
  });
  if (!found && mesh.is_boundary(b)) {
    // The boundary edge into a: the incoming halfedge from b is stored as b's outgoing boundary halfedge.
    mesh.for_each_outgoing(b, [&](Halfedge h) {
      if (mesh.to_vertex(h) == a) found = true;
    });
  }
  return found;
}

}  // namespace

void validate_fit_input(const SurfaceMesh& mesh, const FitInput& input) {
  std::ostringstream m;
  if (input.face_patch.size() != mesh.n_faces()) {
    m << "face_patch has " << input.face_patch.size() << " entries for " << mesh.n_faces() << " faces";
    fail(m.str());
  }
  if (input.patch_sides.empty()) fail("no patches");
  std::vector<std::size_t> faces_per_patch(input.n_patches(), 0);
  for (std::size_t f = 0; f < input.face_patch.size(); ++f) {
    const PatchId p = input.face_patch[f];
    if (!p.valid() || p.index() >= input.n_patches()) {
      m << "face " << f << " has patch id " << p.value() << " out of range";
      fail(m.str());
    }
    ++faces_per_patch[p.index()];
  }
  std::vector<int> uses(input.n_curves(), 0);
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    if (faces_per_patch[p] == 0) {
      m << "patch " << p << " has no faces";
      fail(m.str());
    }
    for (int k = 0; k < 4; ++k) {
      const PatchSide& s = input.patch_sides[p][static_cast<std::size_t>(k)];
      if (!s.curve.valid() || s.curve.index() >= input.n_curves() || input.curve_vertices[s.curve.index()].size() < 2) {
        m << "patch " << p << " side " << k << ": curve " << s.curve.value() << " is out of range or has < 2 vertices";
        fail(m.str());
      }
      ++uses[s.curve.index()];
      const auto& chain = input.curve_vertices[s.curve.index()];
      for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
        if (!chain[i].valid() || chain[i].index() >= mesh.n_vertices() || !chain[i + 1].valid() ||
            chain[i + 1].index() >= mesh.n_vertices() || !joined_by_edge(mesh, chain[i], chain[i + 1])) {
          m << "curve " << s.curve.value() << ": vertices " << i << " and " << i + 1 << " are not joined by a mesh edge";
          fail(m.str());
        }
      }
      const auto next = side_vertices(input, p, (k + 1) % 4);
      if (side_vertices(input, p, k).back() != next.front()) {
        m << "patch " << p << ": side " << k << " does not end where side " << (k + 1) % 4 << " starts";
        fail(m.str());
      }
    }
  }
  // Each patch's boundary loop is simple: patch_disk and the parametrization need a disk whose
  // boundary visits every vertex once (a curve on two sides of one patch, a seam, fails here).
  for (std::size_t p = 0; p < input.n_patches(); ++p) {
    std::vector<std::pair<Vertex, int>> loop;  // vertex, side
    for (int k = 0; k < 4; ++k) {
      const auto chain = side_vertices(input, p, k);
      for (std::size_t i = 0; i + 1 < chain.size(); ++i) loop.emplace_back(chain[i], k);
    }
    std::sort(loop.begin(), loop.end());
    for (std::size_t i = 1; i < loop.size(); ++i)
      if (loop[i].first == loop[i - 1].first) {
        m << "patch " << p << ": its boundary passes vertex " << loop[i].first.value() << " twice (sides " << loop[i - 1].second
          << " and " << loop[i].second << "); a patch must be a disk bounded by its four sides (cut or split it)";
        fail(m.str());
      }
  }
  for (std::size_t c = 0; c < uses.size(); ++c)
    if (uses[c] > 2) {
      m << "curve " << c << " is a side of " << uses[c] << " patches (at most 2)";
      fail(m.str());
    }
}

FitInput fit_input_from_side_chains(std::vector<PatchId> face_patch,
                                    const std::vector<std::array<std::vector<Vertex>, 4>>& side_chains) {
  FitInput in;
  in.face_patch = std::move(face_patch);
  std::map<std::vector<Vertex>, std::size_t> curve_of;  // chain in stored direction -> curve id
  std::vector<int> uses;
  for (std::size_t p = 0; p < side_chains.size(); ++p) {
    std::array<PatchSide, 4> sides;
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& chain = side_chains[p][k];
      if (chain.size() < 2) fail("a side chain needs at least 2 vertices");
      std::vector<Vertex> reversed(chain.rbegin(), chain.rend());
      if (auto it = curve_of.find(chain); it != curve_of.end()) {
        sides[k] = {CurveId(it->second), true};
      } else if (auto jt = curve_of.find(reversed); jt != curve_of.end()) {
        sides[k] = {CurveId(jt->second), false};
      } else {
        curve_of.emplace(chain, in.curve_vertices.size());
        sides[k] = {CurveId(in.curve_vertices.size()), true};
        in.curve_vertices.push_back(chain);
        uses.push_back(0);
      }
      if (++uses[sides[k].curve.index()] > 2) fail("more than two patch sides share one curve");
    }
    in.patch_sides.push_back(sides);
  }
  return in;
}

FitInput fit_input_from_layout(const PatchLayout& layout, const CutLayout& cut, std::vector<PatchId>* patch_origin) {
  FitInput in;
  std::vector<PatchId> dense(layout.patches().size());
  std::vector<PatchId> origin;
  for (std::size_t p = 0; p < layout.patches().size(); ++p) {
    const Patch& patch = layout.patches()[p];
    if (!patch.alive) continue;
    if (!patch.is_quad()) {
      std::ostringstream m;
      m << "patch " << p << " has " << patch.sides.size() << " sides; fitting needs quad patches only";
      fail(m.str());
    }
    dense[p] = PatchId(in.patch_sides.size());
    origin.push_back(PatchId(p));
    in.patch_sides.push_back({patch.sides[0], patch.sides[1], patch.sides[2], patch.sides[3]});
  }
  in.face_patch.reserve(cut.face_patch.size());
  for (const PatchId p : cut.face_patch) in.face_patch.push_back(p.valid() && p.index() < dense.size() ? dense[p.index()] : PatchId());
  in.curve_vertices = cut.curve_vertices;
  if (patch_origin) *patch_origin = std::move(origin);
  return in;
}

}  // namespace meshfit
