// How often corner moves and curve re-routes apply on segmented meshes, the way a user drags them
// in `meshfit view`. Deterministic: the same meshes give the same table.
//   example_edit_landing [--why] MESH...      (--why: print each refusal on stderr)
//
// Per mesh, on the default segmentation (segment_layout's rough layout), up to 20 corners inside
// the mesh and 20 interior curves, evenly spread over their ids:
// - along:  each corner moved a quarter of the way along its first interior curve (by arc length);
// - toward: each corner moved 15, 30 and 50 % of the way towards the centroid of one of its patches
//           (the patches taken in turn), the point put on the surface;
// - reroute 8 px / 40 px: each curve re-routed through the point that far beside its middle, on
//           either side, with 1 px = the bounding-box diagonal / 800 (the model filling the view).
// Columns: applied / tried; exact (the corner ended at the vertex nearest the request, or the
// curve passes through it); progress (mean over applied moves of how much of the way to the
// request the corner went); internal (refusals whose message is the routing's or the cut's own
// words: "no plane reaches", "normal section", "cut:").

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "meshfit/core/error.h"
#include "meshfit/layout/detail/edit_routing.h"
#include "meshfit/layout/edit_corner.h"
#include "meshfit/layout/edit_curve.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/load_mesh.h"

namespace {

using namespace meshfit;

bool print_refusals = false;  // --why: each refusal's message on stderr

struct Tally {
  std::size_t tried = 0, applied = 0, exact = 0, internal = 0;
  double progress = 0;
  void refused(const std::string& why) {
    if (print_refusals) std::cerr << "  refused: " << why << "\n";
    if (why.find("no plane reaches") != std::string::npos || why.find("normal section") != std::string::npos ||
        why.find("cut:") != std::string::npos)
      ++internal;
  }
  void print(const std::string& mesh, const std::string& kind, bool moves) const {
    std::printf("%-14s %-12s %4zu / %-4zu %5.1f %%   exact %4zu", mesh.c_str(), kind.c_str(), applied, tried,
                tried ? 100.0 * static_cast<double>(applied) / static_cast<double>(tried) : 0.0, exact);
    if (moves) std::printf("   progress %5.2f", applied ? progress / static_cast<double>(applied) : 0.0);
    std::printf("   internal %zu\n", internal);
  }
};

std::vector<std::size_t> spread(const std::vector<std::size_t>& ids, std::size_t n) {
  if (ids.size() <= n) return ids;
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(ids[i * ids.size() / n]);
  return out;
}

// The point a fraction t of the way along the path by arc length.
Vec3 along(const SurfaceMesh& m, const std::vector<SurfacePoint>& path, double t) {
  double total = 0;
  for (std::size_t i = 1; i < path.size(); ++i) total += (path[i].position(m) - path[i - 1].position(m)).norm();
  double run = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3 p = path[i - 1].position(m), q = path[i].position(m);
    const double l = (q - p).norm();
    if (run + l >= t * total && l > 0) return p + (t * total - run) / l * (q - p);
    run += l;
  }
  return path.back().position(m);
}

void survey(const std::string& file) {
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(file).build.mesh);
  const PatchLayout layout = segment_layout(mesh).rough.layout;
  const SurfaceMesh& m = layout.base();  // the input, or the segmentation's refined copy of it
  const std::vector<char> all(m.n_faces(), 1);
  auto on_surface = [&](const Vec3& p) { return *detail::closest_on_faces(m, all, p); };
  Vec3 lo = m.position(Vertex(0)), hi = lo;
  for (std::size_t v = 0; v < m.n_vertices(); ++v) lo = lo.cwiseMin(m.position(Vertex(v))), hi = hi.cwiseMax(m.position(Vertex(v)));
  const double px = (hi - lo).norm() / 800;
  const std::string name = file.substr(file.find_last_of('/') + 1);

  std::vector<std::size_t> corners, curves;
  for (std::size_t c = 0; c < layout.corners().size(); ++c) {
    const SurfacePoint& q = layout.corners()[c].point;
    if (layout.corners()[c].alive && q.is_vertex() && !m.is_boundary(q.vertex)) corners.push_back(c);
  }
  for (std::size_t k = 0; k < layout.curves().size(); ++k)
    if (layout.curves()[k].alive && !layout.curves()[k].on_mesh_boundary()) curves.push_back(k);
  corners = spread(corners, 20);
  curves = spread(curves, 20);

  auto move = [&](Tally& t, CornerId c, const Vec3& to) {
    ++t.tried;
    PatchLayout l = layout;
    const Vec3 from = layout.corner(c).point.position(m);
    const Vertex nearest = detail::snap_to_mesh(m, to, "target").vertex;
    try {
      move_corner(l, c, to);
      ++t.applied;
      const SurfacePoint landed = l.corner(c).point;
      if (landed.is_vertex() && landed.vertex == nearest) ++t.exact;
      const double asked = (m.position(nearest) - from).norm();
      t.progress += asked > 0 ? std::clamp(1 - (landed.position(m) - m.position(nearest)).norm() / asked, 0.0, 1.0) : 1.0;
    } catch (const TopologyError& e) {
      t.refused(e.what());
    } catch (const InvalidInputError& e) {
      t.refused(e.what());
    }
  };
  Tally along_t, toward_t;
  const CutLayout cut = layout.cut();  // every move is tried on a copy: the layout stays as it is
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const CornerId c(corners[i]);
    std::vector<PatchId> patches;
    for (std::size_t p = 0; p < layout.patches().size(); ++p) {
      const Patch& patch = layout.patches()[p];
      if (patch.alive && std::any_of(patch.sides.begin(), patch.sides.end(), [&](const PatchSide& s) { return layout.side_start(s) == c; }))
        patches.push_back(PatchId(p));
    }
    for (std::size_t k = 0; k < layout.curves().size(); ++k) {
      const Curve& curve = layout.curves()[k];
      if (!curve.alive || curve.on_mesh_boundary() || (curve.start != c && curve.end != c)) continue;
      move(along_t, c, along(m, curve.path, curve.start == c ? 0.25 : 0.75));
      break;
    }
    if (patches.empty()) continue;
    // The centroid of the patch's base faces (area-weighted), put on the surface.
    const PatchId p = patches[i % patches.size()];
    const Vec3 from = layout.corner(c).point.position(m), centre = on_surface(cut.patch_centroid(p));
    for (const double t : {0.15, 0.3, 0.5}) move(toward_t, c, on_surface(from + t * (centre - from)));
  }
  along_t.print(name, "along 25%", true);
  toward_t.print(name, "toward 15-50", true);

  for (const double d : {8.0, 40.0}) {
    Tally t;
    for (const std::size_t k : curves) {
      const Curve& curve = layout.curves()[k];
      const std::size_t mid = curve.path.size() / 2;
      const Vec3 p = curve.path[mid].position(m);
      const Vec3 tangent = (curve.path[std::min(mid + 1, curve.path.size() - 1)].position(m) - curve.path[mid == 0 ? 0 : mid - 1].position(m));
      const Vec3 normal = detail::normal_at(m, curve.path[mid]);
      Vec3 side = normal.cross(tangent);
      if (!(side.norm() > 0)) continue;
      side.normalize();
      for (const double s : {1.0, -1.0}) {
        ++t.tried;
        const Vec3 through = on_surface(p + s * d * px * side);
        const Vertex target = detail::snap_to_mesh(m, through, "through").vertex;
        PatchLayout l = layout;
        try {
          reroute_curve(l, CurveId(k), through);
          ++t.applied;
          const auto& path = l.curve(CurveId(k)).path;
          if (std::any_of(path.begin(), path.end(), [&](const SurfacePoint& q) { return q.is_vertex() && q.vertex == target; })) ++t.exact;
        } catch (const TopologyError& e) {
          t.refused(e.what());
        } catch (const InvalidInputError& e) {
          t.refused(e.what());
        }
      }
    }
    t.print(name, "reroute " + std::to_string(static_cast<int>(d)) + "px", false);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: example_edit_landing MESH...\n";
    return 2;
  }
  try {
    for (int i = 1; i < argc; ++i) {
      if (std::string(argv[i]) == "--why")
        print_refusals = true;
      else
        survey(argv[i]);
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return exit_code(e);
  }
  return 0;
}
