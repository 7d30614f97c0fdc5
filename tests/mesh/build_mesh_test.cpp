// Every problem the builder knows, each in a small soup made here.

#include "meshfit/mesh/build_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "meshfit/core/error.h"
#include "meshfit/mesh/mesh_info.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/mesh/triangulate_polygon.h"

namespace meshfit {
namespace {

PolygonSoup soup_of(std::vector<Vec3> positions, const std::vector<std::vector<std::int64_t>>& faces) {
  PolygonSoup s;
  s.source = "test.off";
  s.positions = std::move(positions);
  std::uint64_t line = 3 + s.positions.size();
  for (const auto& f : faces) s.add_face(f, line++);
  return s;
}

// Two triangles forming a unit square.
std::vector<Vec3> square() { return {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}; }

const ProblemReport* find(const BuildResult& r, MeshProblem kind) {
  for (const auto& p : r.problems)
    if (p.kind == kind) return &p;
  return nullptr;
}

}  // namespace

TEST(BuildMesh, clean_soup_has_no_problems) {
  const BuildResult r = build_mesh(soup_of(square(), {{0, 1, 2}, {0, 2, 3}}));
  ASSERT_TRUE(r.usable());
  EXPECT_TRUE(r.problems.empty());
  EXPECT_EQ(r.mesh.n_faces(), 2u);
  EXPECT_EQ(r.mesh.n_edges(), 5u);
}

TEST(BuildMesh, empty_mesh_is_refused) {
  const BuildResult r = build_mesh(soup_of(square(), {}));
  EXPECT_FALSE(r.usable());
  ASSERT_NE(find(r, MeshProblem::empty_mesh), nullptr);
  EXPECT_NE(r.refusal().find("test.off"), std::string::npos);
  EXPECT_NE(r.refusal().find("empty"), std::string::npos);
  EXPECT_THROW(build_mesh_or_throw(soup_of(square(), {})), InvalidInputError);
}

TEST(BuildMesh, index_out_of_range_is_refused_with_face_and_line) {
  const BuildResult r = build_mesh(soup_of(square(), {{0, 1, 2}, {0, 2, 7}, {0, -1, 2}}));
  EXPECT_FALSE(r.usable());
  const ProblemReport* p = find(r, MeshProblem::index_out_of_range);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->count, 2u);
  EXPECT_EQ(p->first_faces, (std::vector<std::size_t>{1, 2}));
  EXPECT_NE(p->message.find("face 1 (line 8)"), std::string::npos) << p->message;
}

TEST(BuildMesh, non_finite_coordinate_is_refused) {
  auto pos = square();
  pos[2].x() = std::numeric_limits<double>::quiet_NaN();
  const BuildResult r = build_mesh(soup_of(pos, {{0, 1, 2}, {0, 2, 3}}));
  EXPECT_FALSE(r.usable());
  const ProblemReport* p = find(r, MeshProblem::non_finite_coordinate);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->count, 2u);
  EXPECT_NE(p->message.find("NaN"), std::string::npos);
}

TEST(BuildMesh, unused_non_finite_vertex_is_just_isolated) {
  auto pos = square();
  pos.emplace_back(std::numeric_limits<double>::infinity(), 0, 0);
  const BuildResult r = build_mesh(soup_of(pos, {{0, 1, 2}, {0, 2, 3}}));
  ASSERT_TRUE(r.usable());
  ASSERT_NE(find(r, MeshProblem::isolated_vertex), nullptr);
  EXPECT_EQ(r.mesh.n_vertices(), 4u);
}

TEST(BuildMesh, repeated_vertices_are_removed_or_the_face_dropped) {
  // Face 1 repeats a vertex in a row (a quad that is really a triangle); face 2 collapses to an edge.
  auto pos = square();
  pos.emplace_back(2, 0, 0);
  const BuildResult r = build_mesh(soup_of(pos, {{0, 1, 2}, {1, 4, 4, 2}, {0, 2, 2}, {0, 2, 3}}));
  ASSERT_TRUE(r.usable()) << r.refusal();
  std::size_t total = 0;
  for (const auto& p : r.problems)
    if (p.kind == MeshProblem::repeated_vertex) total += p.count;
  EXPECT_EQ(total, 2u);
  EXPECT_EQ(r.mesh.n_faces(), 3u);
  // Every soup face is accounted for: kept faces list their origin.
  EXPECT_EQ(r.face_origin, (std::vector<std::size_t>{0, 1, 3}));
}

TEST(BuildMesh, polygons_are_triangulated) {
  // An L-shaped hexagon: a fan from vertex 0 would be wrong, ear clipping is not.
  std::vector<Vec3> pos = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(1, 1, 0), Vec3(1, 2, 0), Vec3(0, 2, 0)};
  const BuildResult r = build_mesh(soup_of(pos, {{0, 1, 2, 3, 4, 5}}));
  ASSERT_TRUE(r.usable());
  const ProblemReport* p = find(r, MeshProblem::polygon);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->action, ProblemAction::repaired);
  EXPECT_EQ(r.mesh.n_faces(), 4u);
  double area = 0;
  for (std::size_t f = 0; f < r.mesh.n_faces(); ++f) {
    area += r.mesh.face_area(Face(f));
    EXPECT_GT(r.mesh.face_normal(Face(f)).z(), 0.99);  // same orientation as the polygon
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(BuildMesh, zero_area_faces_are_dropped) {
  auto pos = square();
  pos.emplace_back(0.5, 0, 0);  // on the edge 0-1
  const BuildResult r = build_mesh(soup_of(pos, {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}}));
  ASSERT_TRUE(r.usable());
  const ProblemReport* p = find(r, MeshProblem::zero_area_face);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->first_faces, (std::vector<std::size_t>{2}));
  EXPECT_EQ(r.mesh.n_faces(), 2u);
}

TEST(BuildMesh, duplicate_faces_are_dropped_in_either_orientation) {
  const BuildResult r = build_mesh(soup_of(square(), {{0, 1, 2}, {0, 2, 3}, {1, 2, 0}, {0, 3, 2}}));
  ASSERT_TRUE(r.usable());
  const ProblemReport* p = find(r, MeshProblem::duplicate_face);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->count, 2u);
  EXPECT_EQ(p->first_faces, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(r.mesh.n_faces(), 2u);
}

TEST(BuildMesh, duplicate_inside_a_closed_surface_is_dropped) {
  // Given a closed icosphere with face 7 repeated (reversed) at the end: each of its edges then has
  // 3 faces, yet the copy is a duplicate to drop, not a non-manifold edge to refuse.
  PolygonSoup s = shapes::icosphere(2);
  const auto f7 = s.face(7);
  const std::vector<std::int64_t> copy{f7[0], f7[2], f7[1]};
  s.add_face(copy);
  const BuildResult r = build_mesh(s);
  ASSERT_TRUE(r.usable()) << r.refusal();
  const ProblemReport* p = find(r, MeshProblem::duplicate_face);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->first_faces, (std::vector<std::size_t>{s.n_faces() - 1}));
  EXPECT_EQ(find(r, MeshProblem::non_manifold_edge), nullptr);
  EXPECT_EQ(r.mesh.n_faces(), s.n_faces() - 1);
  EXPECT_EQ(compute_mesh_info(r.mesh).boundary_loops, 0u);
}

TEST(BuildMesh, moved_soup_gives_the_same_mesh) {
  PolygonSoup s = shapes::torus(9, 5);
  const BuildResult copied = build_mesh(s);
  const BuildResult moved = build_mesh(PolygonSoup(s));
  ASSERT_TRUE(moved.usable());
  ASSERT_EQ(moved.mesh.n_faces(), copied.mesh.n_faces());
  EXPECT_TRUE(std::equal(moved.mesh.positions().begin(), moved.mesh.positions().end(), s.positions.begin(), s.positions.end()));
  for (std::size_t h = 0; h < moved.mesh.n_halfedges(); ++h)
    EXPECT_EQ(moved.mesh.opposite(Halfedge(h)), copied.mesh.opposite(Halfedge(h)));
}

TEST(BuildMesh, non_manifold_edge_is_refused) {
  // Three triangles on the edge 0-1.
  std::vector<Vec3> pos = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, -1, 0), Vec3(0.5, 0, 1)};
  const BuildResult r = build_mesh(soup_of(pos, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}));
  EXPECT_FALSE(r.usable());
  const ProblemReport* p = find(r, MeshProblem::non_manifold_edge);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->count, 3u);
  EXPECT_NE(p->message.find("non-manifold edge"), std::string::npos);
  EXPECT_THROW(build_mesh_or_throw(soup_of(pos, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}})), TopologyError);
}

TEST(BuildMesh, inconsistent_orientation_is_repaired) {
  // Icosphere with a few faces reversed: the builder turns them back.
  PolygonSoup s = shapes::icosphere(2);
  for (std::size_t f : {3u, 50u, 51u}) std::swap(s.face_indices[s.face_offsets[f] + 1], s.face_indices[s.face_offsets[f] + 2]);
  const BuildResult r = build_mesh(s);
  ASSERT_TRUE(r.usable()) << r.refusal();
  const ProblemReport* p = find(r, MeshProblem::inconsistent_orientation);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->count, 3u);
  EXPECT_EQ(p->first_faces, (std::vector<std::size_t>{3, 50, 51}));
  EXPECT_EQ(find(r, MeshProblem::inward_orientation), nullptr);
  const MeshInfo info = compute_mesh_info(r.mesh);
  EXPECT_EQ(info.components[0].genus, 0);
}

TEST(BuildMesh, inward_closed_surface_is_turned_outward) {
  PolygonSoup s = shapes::icosphere(1);
  for (std::size_t f = 0; f < s.n_faces(); ++f) std::swap(s.face_indices[s.face_offsets[f] + 1], s.face_indices[s.face_offsets[f] + 2]);
  const BuildResult r = build_mesh(s);
  ASSERT_TRUE(r.usable());
  ASSERT_NE(find(r, MeshProblem::inward_orientation), nullptr);
  for (std::size_t f = 0; f < r.mesh.n_faces(); ++f) EXPECT_GT(r.mesh.face_normal(Face(f)).dot(r.mesh.centroid(Face(f))), 0);
}

TEST(BuildMesh, moebius_strip_is_not_orientable) {
  // A strip of 6 quads whose ends are glued with a half twist.
  const int n = 6;
  std::vector<Vec3> pos;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979 * i / n;
    pos.emplace_back(std::cos(a), std::sin(a), -0.2);
    pos.emplace_back(std::cos(a), std::sin(a), 0.2);
  }
  std::vector<std::vector<std::int64_t>> faces;
  for (int i = 0; i < n; ++i) {
    std::int64_t a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = 2 * ((i + 1) % n) + 1;
    if (i == n - 1) std::swap(c, d);  // the twist
    faces.push_back({a, c, d});
    faces.push_back({a, d, b});
  }
  const BuildResult r = build_mesh(soup_of(pos, faces));
  EXPECT_FALSE(r.usable());
  const ProblemReport* p = find(r, MeshProblem::non_orientable);
  ASSERT_NE(p, nullptr);
  EXPECT_NE(p->message.find("not orientable"), std::string::npos);
}

TEST(BuildMesh, pinched_vertex_is_refused_or_split_with_repair) {
  // Two triangles sharing only vertex 0 (a bow tie).
  std::vector<Vec3> pos = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  const auto soup = soup_of(pos, {{0, 1, 2}, {0, 3, 4}});
  const BuildResult refused = build_mesh(soup);
  EXPECT_FALSE(refused.usable());
  const ProblemReport* p = find(refused, MeshProblem::non_manifold_vertex);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->first_faces, (std::vector<std::size_t>{0}));  // vertex 0
  EXPECT_NE(p->message.find("vertex 0"), std::string::npos);

  BuildOptions repair;
  repair.split_non_manifold_vertices = true;
  const BuildResult split = build_mesh(soup, repair);
  ASSERT_TRUE(split.usable()) << split.refusal();
  EXPECT_EQ(split.mesh.n_vertices(), 6u);
  EXPECT_EQ(split.vertex_origin[5], 0u);
  EXPECT_EQ(compute_mesh_info(split.mesh).components.size(), 2u);
}

TEST(BuildMesh, pinched_closed_fans_are_detected) {
  // Two icospheres glued at one vertex: every fan is closed, still non-manifold.
  PolygonSoup a = shapes::icosphere(1);
  PolygonSoup b = shapes::icosphere(1);
  PolygonSoup s = a;
  const auto base = static_cast<std::int64_t>(s.positions.size());
  const Vec3 shift = a.positions[0] - (-b.positions[0]);
  for (const Vec3& p : b.positions) s.positions.push_back(-p + shift);
  for (std::size_t f = 0; f < b.n_faces(); ++f) {
    std::vector<std::int64_t> face;
    for (auto v : b.face(f)) face.push_back(v == 0 ? 0 : v + base);
    std::swap(face[1], face[2]);  // mirrored copy: keep it outward
    s.add_face(face);
  }
  const BuildResult r = build_mesh(s);
  EXPECT_FALSE(r.usable());
  ASSERT_NE(find(r, MeshProblem::non_manifold_vertex), nullptr);
}

TEST(BuildMesh, stl_style_soup_merges_coincident_vertices) {
  PolygonSoup s;
  s.source = "test.stl";
  s.merge_coincident_vertices = true;
  const auto q = square();
  for (const auto& f : std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}) {
    std::vector<std::int64_t> idx;
    for (int v : f) {
      idx.push_back(static_cast<std::int64_t>(s.positions.size()));
      s.positions.push_back(q[static_cast<std::size_t>(v)]);
    }
    s.add_face(idx);
  }
  const BuildResult r = build_mesh(s);
  ASSERT_TRUE(r.usable());
  const ProblemReport* p = find(r, MeshProblem::coincident_vertices);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->count, 2u);
  EXPECT_EQ(r.mesh.n_vertices(), 4u);
  EXPECT_EQ(find(r, MeshProblem::isolated_vertex), nullptr);  // merged copies are not "isolated"
  EXPECT_EQ(compute_mesh_info(r.mesh).boundary_loops, 1u);
}

TEST(BuildMesh, several_components_are_noted) {
  const BuildResult r = build_mesh(shapes::disjoint_union({shapes::icosphere(1), shapes::icosphere(1)}));
  ASSERT_TRUE(r.usable());
  const ProblemReport* p = find(r, MeshProblem::several_components);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->action, ProblemAction::noted);
  EXPECT_EQ(p->count, 2u);
}

TEST(BuildMesh, every_soup_face_is_kept_or_reported) {
  // A soup with a bit of everything: the kept faces plus the reported drops cover every face.
  auto pos = square();
  pos.emplace_back(0.5, 0, 0);
  pos.emplace_back(5, 5, 5);
  const auto soup = soup_of(pos, {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}, {2, 1, 0}, {3, 3, 0}, {0, 2, 3}});
  const BuildResult r = build_mesh(soup);
  ASSERT_TRUE(r.usable());
  std::size_t dropped = 0;
  for (const auto& p : r.problems)
    if (p.kind == MeshProblem::zero_area_face || p.kind == MeshProblem::duplicate_face ||
        (p.kind == MeshProblem::repeated_vertex && p.message.find("dropped") != std::string::npos))
      dropped += p.count;
  EXPECT_EQ(r.mesh.n_faces() + dropped, soup.n_faces());
}

}  // namespace meshfit

namespace meshfit {

TEST(TriangulatePolygon, midpoints_on_edges_never_give_degenerate_triangles) {
  // A triangle with the midpoint of each edge inserted (as cutting does): the midpoints are
  // collinear with their edges only up to rounding, and no triangle of the result may be flat.
  for (int trial = 0; trial < 200; ++trial) {
    const double s = 0.37 + trial * 0.013;
    std::vector<Vec3> pos = {Vec3(0.1 * s, -0.3, 0.7 * s), Vec3(1.3, 0.2 * s, -0.1), Vec3(0.4, 1.1 * s, 0.3)};
    pos.push_back((pos[0] + pos[1]) / 2);
    pos.push_back((pos[1] + pos[2]) / 2);
    const std::vector<std::int64_t> poly = trial % 2 ? std::vector<std::int64_t>{0, 3, 1, 4, 2} : std::vector<std::int64_t>{0, 1, 4, 2};
    std::vector<std::array<std::int32_t, 3>> tris;
    triangulate_polygon(pos, poly, tris);
    ASSERT_EQ(tris.size(), poly.size() - 2);
    const double full = (pos[1] - pos[0]).cross(pos[2] - pos[0]).norm();
    double total = 0;
    for (const auto& t : tris) {
      const double a = (pos[t[1]] - pos[t[0]]).cross(pos[t[2]] - pos[t[0]]).norm();
      EXPECT_GT(a, 1e-6 * full) << "flat triangle in trial " << trial;
      total += a;
    }
    EXPECT_NEAR(total, full, 1e-12 * full);
  }
}

}  // namespace meshfit
