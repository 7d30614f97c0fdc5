#include "export_check.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "meshfit/export/build_brep.h"
#include "meshfit/fit/deviation.h"
#include "meshfit/export/read_cad.h"
#include "meshfit/export/write_cad.h"
#include "meshfit/mesh/topology.h"

namespace meshfit::test {

FittedNetwork fit_test_network(TestNetwork net, const FitOptions& options) {
  FitResult fit = fit_patches(net.mesh, net.input, options);
  return {std::move(net.mesh), std::move(net.input), std::move(fit.network)};
}

TestNetwork disjoint_union(const TestNetwork& a, const TestNetwork& b, const Vec3& offset) {
  std::vector<Vec3> pos(a.mesh.positions().begin(), a.mesh.positions().end());
  for (const Vec3& x : b.mesh.positions()) pos.push_back(x + offset);
  std::vector<std::array<std::int32_t, 3>> tris(a.mesh.triangles().begin(), a.mesh.triangles().end());
  const auto nv = static_cast<std::int32_t>(a.mesh.n_vertices());
  for (const auto& t : b.mesh.triangles()) tris.push_back({t[0] + nv, t[1] + nv, t[2] + nv});
  TestNetwork u{SurfaceMesh::from_triangles(std::move(pos), std::move(tris)), a.input};
  const auto np = static_cast<std::int32_t>(a.input.n_patches());
  const auto nc = static_cast<std::int32_t>(a.input.n_curves());
  for (const PatchId p : b.input.face_patch) u.input.face_patch.emplace_back(p.value() + np);
  for (auto sides : b.input.patch_sides) {
    for (PatchSide& s : sides) s.curve = CurveId(s.curve.value() + nc);
    u.input.patch_sides.push_back(sides);
  }
  for (auto chain : b.input.curve_vertices) {
    for (Vertex& v : chain) v = Vertex(v.value() + nv);
    u.input.curve_vertices.push_back(std::move(chain));
  }
  return u;
}

TestNetwork without_patches(const TestNetwork& net, const std::vector<std::size_t>& removed) {
  auto gone = [&](std::size_t p) { return std::find(removed.begin(), removed.end(), p) != removed.end(); };
  std::vector<std::int32_t> new_vertex(net.mesh.n_vertices(), -1);
  std::vector<Vec3> pos;
  std::vector<std::array<std::int32_t, 3>> tris;
  std::vector<std::size_t> new_patch(net.input.n_patches(), 0);
  for (std::size_t p = 0, k = 0; p < new_patch.size(); ++p)
    if (!gone(p)) new_patch[p] = k++;
  std::vector<PatchId> face_patch;
  auto vertex = [&](Vertex v) {
    std::int32_t& n = new_vertex[v.index()];
    if (n < 0) {
      n = static_cast<std::int32_t>(pos.size());
      pos.push_back(net.mesh.position(v));
    }
    return n;
  };
  for (std::size_t f = 0; f < net.mesh.n_faces(); ++f) {
    const std::size_t p = net.input.face_patch[f].index();
    if (gone(p)) continue;
    const auto vs = net.mesh.vertices(Face(static_cast<std::int32_t>(f)));
    tris.push_back({vertex(vs[0]), vertex(vs[1]), vertex(vs[2])});
    face_patch.emplace_back(static_cast<std::int32_t>(new_patch[p]));
  }
  std::vector<std::array<std::vector<Vertex>, 4>> chains;
  for (std::size_t p = 0; p < net.input.n_patches(); ++p) {
    if (gone(p)) continue;
    std::array<std::vector<Vertex>, 4> sides;
    for (int k = 0; k < 4; ++k)
      for (const Vertex v : side_vertices(net.input, p, k)) sides[static_cast<std::size_t>(k)].emplace_back(vertex(v));
    chains.push_back(std::move(sides));
  }
  TestNetwork out{SurfaceMesh::from_triangles(std::move(pos), std::move(tris)), {}};
  out.input = fit_input_from_side_chains(std::move(face_patch), chains);
  return out;
}

namespace {

double diagonal(const SurfaceMesh& mesh) {
  Vec3 lo = mesh.positions()[0], hi = lo;
  for (const Vec3& x : mesh.positions()) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  return (hi - lo).norm();
}

}  // namespace

void check_cad_export(const SurfaceMesh& mesh, const FitInput& input, const PatchNetwork& network,
                      const std::filesystem::path& dir) {
  // Expected: per mesh component closed or open; boundary loops.
  const FaceComponents components = face_components(mesh);
  const auto loops = boundary_loops(mesh);
  std::vector<bool> open(components.count, false);
  for (const auto& loop : loops) open[static_cast<std::size_t>(components.component[mesh.face(loop.front()).index()])] = true;
  const auto n_open = static_cast<std::size_t>(std::count(open.begin(), open.end(), true));
  const std::size_t n_closed = components.count - n_open;

  const BrepShape shape = build_brep(network, input.patch_sides);
  const ShapeSummary built = summarize_shape(shape);
  EXPECT_TRUE(built.valid) << built.check_message;

  const auto step = dir / "check.step";
  write_step(step, shape);
  const BrepShape step_back = read_cad(step);
  const ShapeSummary s = summarize_shape(step_back);
  EXPECT_TRUE(s.valid) << s.check_message;
  EXPECT_EQ(s.faces, network.patches.size());
  EXPECT_EQ(s.shells, components.count);
  EXPECT_EQ(s.closed_shells, n_closed);
  EXPECT_EQ(s.solids, n_closed);
  EXPECT_EQ(s.free_edge_loops, loops.size());
  EXPECT_EQ(s.open_free_edge_chains, 0u);
  if (loops.empty()) {
    EXPECT_EQ(s.free_edges, 0u);
  }

  const std::vector<Vec3> points(mesh.positions().begin(), mesh.positions().end());
  // Faces in the read-back shape: build_brep puts the solids first, then the open shells, each
  // component's patches ascending, components in order of their lowest patch.
  std::vector<std::size_t> patch_component(input.n_patches(), 0);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f)
    patch_component[input.face_patch[f].index()] = static_cast<std::size_t>(components.component[f]);
  std::vector<std::size_t> face_of_patch(input.n_patches(), 0);
  std::size_t next_face = 0;
  for (const bool want_open : {false, true}) {
    std::vector<char> done(components.count, 0);
    for (std::size_t p = 0; p < input.n_patches(); ++p) {
      const std::size_t c = patch_component[p];
      if (open[c] != want_open || done[c]) continue;
      done[c] = 1;
      for (std::size_t q = p; q < input.n_patches(); ++q)
        if (patch_component[q] == c) face_of_patch[q] = next_face++;
    }
  }
  auto patches = vertex_patches(mesh, input);
  for (auto& list : patches)
    for (std::size_t& p : list) p = face_of_patch[p];
  // Seeded where our projection found each closest point, so that OpenCASCADE's sampled global
  // search is helped where it misses a minimum on a folded face; a nearer point anywhere on the
  // read-back faces still shows up through that global search.
  const std::vector<VertexClosestPoint> closest = vertex_closest_points(mesh, input, network);
  std::vector<double> fitted(points.size());
  std::vector<FaceSeed> seeds(points.size());
  for (std::size_t v = 0; v < points.size(); ++v) {
    fitted[v] = closest[v].closest.distance;
    if (!patches[v].empty()) seeds[v] = {face_of_patch[closest[v].patch], closest[v].closest.u, closest[v].closest.v};
  }
  const std::vector<double> read_back = distances_to_faces(step_back, points, patches, seeds);
  const double tol = 1e-9 * diagonal(mesh);
  std::size_t bad = 0;
  for (std::size_t v = 0; v < points.size(); ++v)
    if (!(std::abs(fitted[v] - read_back[v]) <= tol) && bad++ < 5)
      ADD_FAILURE() << "vertex " << v << ": fitted network " << fitted[v] << ", STEP read-back " << read_back[v];
  EXPECT_EQ(bad, 0u) << bad << " of " << points.size() << " vertices' distances disagree by more than " << tol;

  const auto iges = dir / "check.iges";
  write_iges(iges, shape);
  const ShapeSummary i = summarize_shape(read_cad(iges));
  EXPECT_TRUE(i.valid) << i.check_message;
  EXPECT_EQ(i.faces, network.patches.size());
}

}  // namespace meshfit::test
