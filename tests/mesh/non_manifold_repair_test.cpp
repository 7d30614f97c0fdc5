// Non-manifold input: edges of 3 or more faces are refused, naming --repair; with the repair the
// surface is cut along them into manifold sheets, each oriented on its own, every change reported
// with its place; `meshfit fit --repair` fits the sheets as shells. Files without faces are
// refused as what they are.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/mesh_info.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

// `fins` rectangular sheets of n x m quads (two triangles each) around the x axis, at equal angles,
// all sharing the n edges of the segment 0 <= x <= 1 on the axis: each of those edges has `fins`
// faces, one a fin. Fin k's faces run the opposite way when bit k
// of `reversed` is set; with `half_reversed`, every other face of fin 0 is reversed too.
PolygonSoup book(int fins, int n, int m, unsigned reversed = 0, bool half_reversed = false) {
  PolygonSoup s;
  s.source = "book.off";
  for (int i = 0; i <= n; ++i) s.positions.emplace_back(static_cast<double>(i) / n, 0, 0);
  for (int k = 0; k < fins; ++k) {
    const double a = 2 * std::numbers::pi * k / fins;
    const auto base = static_cast<std::int64_t>(s.positions.size());
    for (int j = 1; j <= m; ++j)
      for (int i = 0; i <= n; ++i) s.positions.emplace_back(static_cast<double>(i) / n, std::cos(a) * j / m, std::sin(a) * j / m);
    auto v = [&](int i, int j) -> std::int64_t { return j == 0 ? i : base + (j - 1) * (n + 1) + i; };
    int f = 0;
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < n; ++i)
        for (std::vector<std::int64_t> t : {std::vector<std::int64_t>{v(i, j), v(i + 1, j), v(i + 1, j + 1)},
                                            std::vector<std::int64_t>{v(i, j), v(i + 1, j + 1), v(i, j + 1)}}) {
          const bool flip = ((reversed >> k) & 1u) != 0 || (half_reversed && k == 0 && f % 2 == 1);
          if (flip) std::swap(t[1], t[2]);
          s.add_face(t);
          ++f;
        }
  }
  return s;
}

std::string off_text(const PolygonSoup& s) {
  std::ostringstream o;
  o << "OFF\n" << s.n_vertices() << " " << s.n_faces() << " 0\n";
  for (const Vec3& p : s.positions) o << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (std::size_t f = 0; f < s.n_faces(); ++f) {
    const auto face = s.face(f);
    o << face.size();
    for (auto v : face) o << " " << v;
    o << "\n";
  }
  return o.str();
}

const ProblemReport* find(const BuildResult& r, MeshProblem kind) {
  for (const auto& p : r.problems)
    if (p.kind == kind) return &p;
  return nullptr;
}

BuildOptions repair() {
  BuildOptions o;
  o.split_non_manifold_vertices = true;
  o.cut_non_manifold_edges = true;
  return o;
}

TEST(NonManifoldRepair, without_repair_the_refusal_names_repair_and_what_it_does) {
  const BuildResult r = build_mesh(book(3, 4, 3));
  ASSERT_FALSE(r.usable());
  const ProblemReport* p = find(r, MeshProblem::non_manifold_edge);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->action, ProblemAction::refused);
  EXPECT_EQ(p->count, 12u);  // the faces on the 4 shared edges, 3 each
  EXPECT_NE(p->message.find("use --repair to cut the surface along such edges into manifold sheets"), std::string::npos) << p->message;
}

TEST(NonManifoldRepair, three_fins_on_one_line_become_three_open_sheets) {
  const int n = 4, m = 3;
  const BuildResult r = build_mesh(book(3, n, m), repair());
  ASSERT_TRUE(r.usable()) << r.refusal();
  EXPECT_EQ(r.mesh.n_faces(), 3u * 2 * n * m);
  const MeshInfo info = compute_mesh_info(r.mesh);
  ASSERT_EQ(info.components.size(), 3u);
  for (const auto& c : info.components) {
    EXPECT_EQ(c.boundary_loops, 1u);  // each fin a disc
    EXPECT_EQ(c.genus, 0);
    EXPECT_EQ(c.faces, 2u * n * m);
  }
  // The axis' n + 1 vertices are one copy a fin.
  EXPECT_EQ(r.mesh.n_vertices(), 3u * (n + 1) * (m + 1));
  const ProblemReport* e = find(r, MeshProblem::non_manifold_edge);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->action, ProblemAction::repaired);
  EXPECT_EQ(e->count, 3u * n);
  // Every change with its place: the edges by their ends and midpoints, the split vertices.
  EXPECT_NE(e->message.find("4 non-manifold edges: edge 0-1 (3 faces) at (0.125, 0, 0)"), std::string::npos) << e->message;
  EXPECT_NE(e->message.find("cut along them into manifold sheets, each oriented on its own"), std::string::npos) << e->message;
  const ProblemReport* v = find(r, MeshProblem::non_manifold_vertex);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->action, ProblemAction::repaired);
  EXPECT_EQ(v->count, static_cast<std::size_t>(n + 1));
  EXPECT_NE(v->message.find("vertex 0 at (0, 0, 0)"), std::string::npos) << v->message;
  for (std::size_t k = 0; k < r.vertex_origin.size(); ++k) {
    EXPECT_EQ(r.mesh.position(Vertex(static_cast<std::int32_t>(k))), book(3, n, m).positions[r.vertex_origin[k]]) << "no vertex moves";
  }
}

TEST(NonManifoldRepair, each_sheet_is_oriented_on_its_own) {
  // Fin 1 runs the other way from fins 0 and 2, and fin 0 disagrees with itself: as one surface
  // there is no consistent orientation; cut, each sheet takes the orientation most of its faces
  // have. (Fins 1 and 2 enclose a wedge with their normals out of it, but pairing them would leave
  // fin 0 a second edge between the same vertices: all three are cut.)
  const BuildResult r = build_mesh(book(3, 4, 3, 0b010, true), repair());
  ASSERT_TRUE(r.usable()) << r.refusal();
  EXPECT_EQ(find(r, MeshProblem::non_orientable), nullptr);
  const ProblemReport* o = find(r, MeshProblem::inconsistent_orientation);
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->count, 12u);  // half of fin 0's 24 faces, nothing of fins 1 and 2
  EXPECT_EQ(compute_mesh_info(r.mesh).components.size(), 3u);
}

TEST(NonManifoldRepair, two_solids_that_touch_along_an_edge_stay_closed) {
  // Two tetrahedra on the edge 0-1, in opposite quadrants about it, each oriented outward.
  const std::vector<Vec3> pos = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, 0, 1), Vec3(0.5, -1, 0), Vec3(0.5, 0, -1)};
  PolygonSoup s;
  s.source = "touching.off";
  s.positions = pos;
  for (std::array<std::int64_t, 4> t : {std::array<std::int64_t, 4>{0, 1, 2, 3}, std::array<std::int64_t, 4>{0, 1, 4, 5}}) {
    const Vec3 &a = pos[t[0]], &b = pos[t[1]], &c = pos[t[2]], &d = pos[t[3]];
    if ((b - a).cross(c - a).dot(d - a) < 0) std::swap(t[2], t[3]);
    for (const std::vector<std::int64_t>& f : {std::vector<std::int64_t>{t[0], t[2], t[1]}, std::vector<std::int64_t>{t[0], t[1], t[3]},
                                               std::vector<std::int64_t>{t[0], t[3], t[2]}, std::vector<std::int64_t>{t[1], t[2], t[3]}})
      s.add_face(f);
  }
  const BuildResult r = build_mesh(s, repair());
  ASSERT_TRUE(r.usable()) << r.refusal();
  const MeshInfo info = compute_mesh_info(r.mesh);
  ASSERT_EQ(info.components.size(), 2u);
  for (const auto& c : info.components) {
    EXPECT_EQ(c.boundary_loops, 0u) << "closed, no slit along the edge";
    EXPECT_EQ(c.euler_characteristic, 2);
  }
  EXPECT_EQ(find(r, MeshProblem::inconsistent_orientation), nullptr);
  EXPECT_EQ(find(r, MeshProblem::inward_orientation), nullptr);
  const ProblemReport* e = find(r, MeshProblem::non_manifold_edge);
  ASSERT_NE(e, nullptr);
  EXPECT_NE(e->message.find("(2 pairs of faces that enclose a solid wedge there kept together)"), std::string::npos) << e->message;
}

TEST(NonManifoldRepair, a_sheet_that_meets_itself_along_a_cut_edge_is_joined_there_again) {
  // A closed tetrahedron 0-1-2-3 and a fin 0-1-4 on its edge 0-1, the fin's face running along the
  // edge like one of the tetrahedron's: no pairing encloses every face, so the edge is cut; the
  // tetrahedron's two faces there still share both vertices (one fan each), so they are joined again.
  const std::vector<Vec3> pos = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, 0.3, 1), Vec3(0.5, -1, -1)};
  PolygonSoup s;
  s.source = "fin.off";
  s.positions = pos;
  for (const std::vector<std::int64_t>& f : {std::vector<std::int64_t>{0, 2, 1}, std::vector<std::int64_t>{0, 1, 3},
                                             std::vector<std::int64_t>{0, 3, 2}, std::vector<std::int64_t>{1, 2, 3},
                                             std::vector<std::int64_t>{0, 1, 4}})
    s.add_face(f);
  const BuildResult r = build_mesh(s, repair());
  ASSERT_TRUE(r.usable()) << r.refusal();
  const MeshInfo info = compute_mesh_info(r.mesh);
  ASSERT_EQ(info.components.size(), 2u);
  std::size_t closed = 0;
  for (const auto& c : info.components) closed += c.boundary_loops == 0 ? 1 : 0;
  EXPECT_EQ(closed, 1u) << "the tetrahedron is closed again";
  const ProblemReport* e = find(r, MeshProblem::non_manifold_edge);
  ASSERT_NE(e, nullptr);
  EXPECT_NE(e->message.find("1 cut edge was joined again where a sheet meets itself"), std::string::npos) << e->message;
}

TEST(NonManifoldRepair, a_fin_on_a_plane_cuts_the_plane_into_two_sheets) {
  // Four fins at right angles are two planes crossing: an edge of 4 faces, 4 sheets.
  const BuildResult r = build_mesh(book(4, 3, 2), repair());
  ASSERT_TRUE(r.usable()) << r.refusal();
  EXPECT_EQ(compute_mesh_info(r.mesh).components.size(), 4u);
  const ProblemReport* e = find(r, MeshProblem::non_manifold_edge);
  ASSERT_NE(e, nullptr);
  EXPECT_NE(e->message.find("(4 faces)"), std::string::npos) << e->message;
}

TEST(NonManifoldRepair, random_tangles_are_repaired_into_manifold_meshes_or_refused_by_name) {
  // Triangles on few vertices: edges of 3 to 8 faces, pinched vertices, flipped faces, duplicates.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    PolygonSoup s;
    s.source = "tangle.off";
    const int n = 6 + trial % 10;
    for (int v = 0; v < n; ++v) s.positions.emplace_back(coordinate(random), coordinate(random), coordinate(random));
    for (int f = 0; f < 3 * n; ++f) {
      const std::int64_t a = random() % n, b = random() % n, c = random() % n;
      const std::int64_t face[3] = {a, b, c};
      s.add_face(face);
    }
    const BuildResult r = build_mesh(s, repair());
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_EQ(find(r, MeshProblem::non_manifold_edge) != nullptr && find(r, MeshProblem::non_manifold_edge)->action == ProblemAction::refused,
              false);
    if (!r.usable()) {
      // Only a surface no orientation fits (a Moebius-like loop of faces) is left to refuse.
      for (const auto& p : r.problems)
        if (p.action == ProblemAction::refused) {
          EXPECT_TRUE(p.kind == MeshProblem::non_orientable || p.kind == MeshProblem::empty_mesh) << p.message;
        }
      continue;
    }
    // A manifold mesh: the same triangles again make a valid SurfaceMesh on their own.
    std::vector<std::array<std::int32_t, 3>> tris;
    for (std::size_t f = 0; f < r.mesh.n_faces(); ++f) {
      const auto vs = r.mesh.vertices(Face(static_cast<std::int32_t>(f)));
      tris.push_back({vs[0].value(), vs[1].value(), vs[2].value()});
    }
    EXPECT_NO_THROW(SurfaceMesh::from_triangles(std::vector<Vec3>(r.mesh.positions().begin(), r.mesh.positions().end()), tris));
  }
}

TEST(NonManifoldRepair, fit_with_repair_gives_one_shell_a_sheet_and_reports_the_cut) {
  test::TempDir dir;
  test::write_file(dir / "book.off", off_text(book(3, 8, 6)));
  const test::CliResult refused = test::run_cli({"fit", (dir / "book.off").string(), "-o", (dir / "a.step").string()});
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_NE(refused.err.find("non-manifold edge"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("use --repair"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "a.step"));

  const test::CliResult r =
      test::run_cli({"fit", (dir / "book.off").string(), "--repair", "-o", (dir / "b.step").string(), "--report", (dir / "r.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("book.off: 24 faces have an edge shared by 3 or more faces (8 non-manifold edges: edge 0-1"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("book.off: 9 vertices are non-manifold (faces around it form several fans) (first: vertex 0 at (0, 0, 0)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("repaired: "), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  EXPECT_EQ(j["shape"]["shells"].get<int>(), 3) << j["shape"].dump();
  EXPECT_EQ(j["shape"]["solids"].get<int>(), 0);
  bool cut = false;
  for (const auto& p : j["problems"]) cut |= p["kind"] == "non_manifold_edge" && p["action"] == "repaired";
  EXPECT_TRUE(cut) << j["problems"].dump();
}

TEST(NonManifoldRepair, a_point_cloud_is_refused_as_one) {
  test::TempDir dir;
  test::write_file(dir / "points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  const test::CliResult r = test::run_cli({"fit", (dir / "points.off").string(), "-o", (dir / "a.step").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("it has no faces, only 3 vertices (a point cloud, not a surface)"), std::string::npos) << r.err;
  test::write_file(dir / "nothing.off", "OFF\n0 0 0\n");
  const test::CliResult e = test::run_cli({"fit", (dir / "nothing.off").string(), "-o", (dir / "b.step").string()});
  EXPECT_EQ(e.exit_code, 3);
  EXPECT_NE(e.err.find("it has no vertices and no faces"), std::string::npos) << e.err;
}

}  // namespace
}  // namespace meshfit
