// Local midpoint refinement: conforming, same surface, same topology.

#include "meshfit/mesh/refine.h"

#include <algorithm>
#include <array>
#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/mesh_info.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {

SurfaceMesh mesh_of(const PolygonSoup& soup) { return build_mesh_or_throw(soup).mesh; }

double area(const SurfaceMesh& m) {
  double a = 0;
  for (std::size_t f = 0; f < m.n_faces(); ++f) a += m.face_area(Face(f));
  return a;
}

double area_of_origin(const RefineResult& r, Face origin) {
  double a = 0;
  for (std::size_t f = 0; f < r.mesh.n_faces(); ++f)
    if (r.face_origin[f] == origin) a += r.mesh.face_area(Face(f));
  return a;
}

// Checks every invariant of a refinement of `mesh`.
void expect_refinement_of(const SurfaceMesh& mesh, const RefineResult& r) {
  const SurfaceMesh& out = r.mesh;
  // Old vertices keep their index and position (bitwise).
  ASSERT_GE(out.n_vertices(), mesh.n_vertices());
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) EXPECT_EQ(out.position(Vertex(v)), mesh.position(Vertex(v))) << v;
  EXPECT_EQ(out.n_vertices() - mesh.n_vertices(), r.split_edges);

  // Every new vertex is bitwise the midpoint of an old edge, each edge at most once.
  std::map<std::pair<std::int32_t, std::int32_t>, int> used;
  std::map<std::array<double, 3>, std::pair<std::int32_t, std::int32_t>> midpoints;
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) {
    const Halfedge h = mesh.halfedge(Edge(e));
    const Vec3 m = (mesh.position(mesh.from_vertex(h)) + mesh.position(mesh.to_vertex(h))) / 2.0;
    midpoints[{m.x(), m.y(), m.z()}] = {mesh.from_vertex(h).value(), mesh.to_vertex(h).value()};
  }
  for (std::size_t v = mesh.n_vertices(); v < out.n_vertices(); ++v) {
    const Vec3& p = out.position(Vertex(v));
    const auto it = midpoints.find({p.x(), p.y(), p.z()});
    ASSERT_NE(it, midpoints.end()) << "vertex " << v << " is not an edge midpoint";
    EXPECT_EQ(++used[it->second], 1) << "edge split twice";
  }

  // Each old face is covered by its children: same area, same normal; face_origin is in range.
  ASSERT_EQ(r.face_origin.size(), out.n_faces());
  for (const Face o : r.face_origin) ASSERT_LT(o.index(), mesh.n_faces());
  EXPECT_NEAR(area(out), area(mesh), 1e-12 * area(mesh));
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) EXPECT_NEAR(area_of_origin(r, Face(f)), mesh.face_area(Face(f)), 1e-12 * mesh.face_area(Face(f)));
  for (std::size_t f = 0; f < out.n_faces(); ++f)
    EXPECT_GT(out.face_normal(Face(f)).dot(mesh.face_normal(r.face_origin[f])), 1 - 1e-9) << "face " << f << " flipped or off its parent";

  // Conforming and the same topology: the triangles rebuild as a manifold with the same counts.
  const SurfaceMesh rebuilt = SurfaceMesh::from_triangles(std::vector<Vec3>(out.positions().begin(), out.positions().end()),
                                                          {out.triangles().begin(), out.triangles().end()});
  const MeshInfo a = compute_mesh_info(mesh), b = compute_mesh_info(rebuilt);
  EXPECT_EQ(b.boundary_loops, a.boundary_loops);
  ASSERT_EQ(b.components.size(), a.components.size());
  for (std::size_t c = 0; c < a.components.size(); ++c) {
    EXPECT_EQ(b.components[c].genus, a.components[c].genus);
    EXPECT_EQ(b.components[c].boundary_loops, a.components[c].boundary_loops);
  }
  // Children count: 4 per red face, 2 per green face, 1 otherwise.
  EXPECT_EQ(out.n_faces(), mesh.n_faces() + 3 * r.red_faces + r.green_faces);
}

TEST(RefineFaces, marking_none_keeps_the_mesh) {
  const SurfaceMesh mesh = mesh_of(shapes::torus(12, 6));
  const std::vector<char> marks(mesh.n_faces(), 0);
  const RefineResult r = refine_faces(mesh, marks);
  expect_refinement_of(mesh, r);
  EXPECT_EQ(r.mesh.n_faces(), mesh.n_faces());
  EXPECT_EQ(r.mesh.n_vertices(), mesh.n_vertices());
  EXPECT_TRUE(std::equal(mesh.triangles().begin(), mesh.triangles().end(), r.mesh.triangles().begin()));
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) EXPECT_EQ(r.face_origin[f], Face(f));
}

TEST(RefineFaces, marking_all_gives_four_times_the_faces) {
  for (const PolygonSoup& soup : {shapes::icosphere(2), shapes::plane_grid(5, 4), shapes::holed_plate(2, 3)}) {
    const SurfaceMesh mesh = mesh_of(soup);
    const std::vector<char> marks(mesh.n_faces(), 1);
    const RefineResult r = refine_faces(mesh, marks);
    expect_refinement_of(mesh, r);
    EXPECT_EQ(r.mesh.n_faces(), 4 * mesh.n_faces()) << soup.source;
    EXPECT_EQ(r.split_edges, mesh.n_edges()) << soup.source;
    EXPECT_EQ(r.green_faces, 0u) << soup.source;
  }
}

TEST(RefineFaces, one_face_is_closed_by_three_bisections) {
  // Given one interior face of a grid, when it alone is marked,
  // then its three neighbours are bisected and nothing else changes.
  const SurfaceMesh mesh = mesh_of(shapes::plane_grid(6, 6));
  std::vector<char> marks(mesh.n_faces(), 0);
  Face inner;
  for (std::size_t f = 0; f < mesh.n_faces() && !inner.valid(); ++f) {
    bool interior = true;
    for (int i = 0; i < 3; ++i) interior = interior && mesh.adjacent_face(Face(f), i).valid();
    if (interior) inner = Face(f);
  }
  ASSERT_TRUE(inner.valid());
  marks[inner.index()] = 1;
  const RefineResult r = refine_faces(mesh, marks);
  expect_refinement_of(mesh, r);
  EXPECT_EQ(r.red_faces, 1u);
  EXPECT_EQ(r.green_faces, 3u);
  EXPECT_EQ(r.split_edges, 3u);
}

TEST(RefineFaces, closure_spreads_to_faces_with_two_split_edges) {
  // Given scattered marks on a closed and an open mesh, the refinement stays conforming, and no
  // face was left with two split edges (a face is red, green or untouched).
  for (const PolygonSoup& soup : {shapes::torus(20, 8), shapes::open_cylinder(16, 6), shapes::holed_plate(2, 2)}) {
    const SurfaceMesh mesh = mesh_of(soup);
    std::vector<char> marks(mesh.n_faces(), 0);
    for (std::size_t f = 0; f < mesh.n_faces(); f += 7) marks[f] = 1;
    const RefineResult r = refine_faces(mesh, marks);
    expect_refinement_of(mesh, r);
    EXPECT_GE(r.red_faces, (mesh.n_faces() + 6) / 7) << soup.source;
  }
}

TEST(RefineFaces, refines_again) {
  // Refining a refined mesh (green faces included) is still conforming.
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(1));
  std::vector<char> marks(mesh.n_faces(), 0);
  marks[3] = 1;
  const RefineResult once = refine_faces(mesh, marks);
  std::vector<char> again(once.mesh.n_faces(), 0);
  for (std::size_t f = 0; f < once.mesh.n_faces(); ++f) again[f] = once.face_origin[f] != Face(3);
  const RefineResult twice = refine_faces(once.mesh, again);
  expect_refinement_of(once.mesh, twice);
}

TEST(RefineFaces, wrong_mark_count_is_an_input_error) {
  const SurfaceMesh mesh = mesh_of(shapes::icosphere(0));
  const std::vector<char> marks(3, 1);
  EXPECT_THROW(refine_faces(mesh, marks), InvalidInputError);
}

}  // namespace
}  // namespace meshfit
