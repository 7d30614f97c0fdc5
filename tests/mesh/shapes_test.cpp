// Meshes made in code have known topology: check Euler characteristic, boundary loops, genus.

#include "meshfit/mesh/shapes.h"

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/mesh_info.h"

namespace meshfit {
namespace {

struct Expected {
  std::string name;
  PolygonSoup soup;
  long euler;
  std::size_t boundary_loops;
  int genus;
};

MeshInfo info_of(const PolygonSoup& soup, BuildResult* out = nullptr) {
  BuildResult r = build_mesh(soup);
  EXPECT_TRUE(r.usable()) << r.refusal();
  // Shapes are built clean: no problem may be reported.
  for (const auto& p : r.problems)
    if (p.action != ProblemAction::noted) ADD_FAILURE() << soup.source << ": " << p.message;
  MeshInfo info = compute_mesh_info(r.mesh);
  if (out) *out = std::move(r);
  return info;
}

}  // namespace

TEST(Shapes, known_topology) {
  const std::vector<Expected> cases = {
      {"plane", shapes::plane_grid(7, 5), 1, 1, 0},
      {"height_field", shapes::height_field(9, 4, [](double x, double y) { return x * y; }), 1, 1, 0},
      {"icosphere0", shapes::icosphere(0), 2, 0, 0},
      {"icosphere3", shapes::icosphere(3), 2, 0, 0},
      {"cylinder", shapes::open_cylinder(12, 5), 0, 2, 0},
      {"torus", shapes::torus(16, 8), 0, 0, 1},
      {"genus0_plate", shapes::holed_plate(0, 2), 2, 0, 0},
      {"genus2", shapes::holed_plate(2, 3), -2, 0, 2},
      {"genus3", shapes::holed_plate(3, 1), -4, 0, 3},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const MeshInfo info = info_of(c.soup);
    ASSERT_EQ(info.components.size(), 1u);
    EXPECT_EQ(info.components[0].euler_characteristic, c.euler);
    EXPECT_EQ(info.boundary_loops, c.boundary_loops);
    EXPECT_EQ(info.components[0].genus, c.genus);
    EXPECT_EQ(static_cast<long>(info.vertices) - static_cast<long>(info.edges) + static_cast<long>(info.faces), c.euler);
  }
}

TEST(Shapes, face_counts_follow_the_construction) {
  EXPECT_EQ(shapes::icosphere(2).n_faces(), 20u * 16u);
  EXPECT_EQ(shapes::plane_grid(4, 3).n_faces(), 2u * 4u * 3u);
  EXPECT_EQ(shapes::torus(10, 6).n_faces(), 2u * 10u * 6u);
}

TEST(Shapes, icosphere_lies_on_unit_sphere) {
  const PolygonSoup s = shapes::icosphere(3);
  for (const Vec3& p : s.positions) EXPECT_NEAR(p.norm(), 1.0, 1e-12);
}

TEST(Shapes, closed_shapes_are_oriented_outward) {
  // Signed volume of a closed, outward oriented surface is positive: for the unit icosphere close to 4π/3.
  BuildResult r;
  info_of(shapes::icosphere(4), &r);
  double volume = 0;
  for (std::size_t f = 0; f < r.mesh.n_faces(); ++f) {
    const auto v = r.mesh.vertices(Face(f));
    volume += r.mesh.position(v[0]).dot(r.mesh.position(v[1]).cross(r.mesh.position(v[2]))) / 6.0;
  }
  EXPECT_NEAR(volume, 4.0 / 3.0 * 3.14159265358979, 0.05);
  BuildResult plate;
  info_of(shapes::holed_plate(2, 2), &plate);
  double plate_volume = 0;
  for (std::size_t f = 0; f < plate.mesh.n_faces(); ++f) {
    const auto v = plate.mesh.vertices(Face(f));
    plate_volume += plate.mesh.position(v[0]).dot(plate.mesh.position(v[1]).cross(plate.mesh.position(v[2]))) / 6.0;
  }
  // 5x3 cells minus two holes, thickness 0.5.
  EXPECT_NEAR(plate_volume, 13 * 0.5, 1e-9);
}

TEST(Shapes, disjoint_union_keeps_components_apart) {
  const MeshInfo info = info_of(shapes::disjoint_union({shapes::icosphere(1), shapes::torus(8, 5), shapes::plane_grid(3, 3)}));
  ASSERT_EQ(info.components.size(), 3u);
  EXPECT_EQ(info.components[0].genus, 0);
  EXPECT_EQ(info.components[1].genus, 1);
  EXPECT_EQ(info.components[2].boundary_loops, 1u);
}

TEST(Shapes, perforated_sphere_has_separate_holes_of_five_or_six_edges) {
  for (const int spacing : {3, 6}) {
    SCOPED_TRACE("spacing " + std::to_string(spacing));
    BuildResult built;
    const MeshInfo info = info_of(shapes::perforated_sphere(3, spacing, 7), &built);
    ASSERT_TRUE(built.usable());
    ASSERT_EQ(info.components.size(), 1u);
    EXPECT_EQ(info.components[0].genus, 0);
    EXPECT_GE(info.boundary_loops, spacing == 3 ? 40u : 8u);
    const SurfaceMesh& m = built.mesh;
    // Every boundary vertex on one hole (no two holes touch) and each hole 5 or 6 edges.
    std::size_t boundary_edges = 0;
    for (std::size_t e = 0; e < m.n_edges(); ++e) boundary_edges += m.is_boundary(Edge(e));
    EXPECT_GE(boundary_edges, 5 * info.boundary_loops);
    EXPECT_LE(boundary_edges, 6 * info.boundary_loops);
    for (std::size_t v = 0; v < m.n_vertices(); ++v) {
      int boundary_out = 0;
      m.for_each_outgoing(Vertex(v), [&](Halfedge h) { boundary_out += m.is_boundary(h); });
      EXPECT_LE(boundary_out, 1) << "vertex " << v;
    }
  }
  EXPECT_THROW(shapes::perforated_sphere(3, 2, 1), InvalidInputError);
}

TEST(Shapes, by_name_knows_its_catalogue) {
  for (const auto& [name, description] : shapes::catalogue()) {
    SCOPED_TRACE(name);
    const PolygonSoup s = shapes::by_name(name);
    EXPECT_GT(s.n_faces(), 0u);
    EXPECT_EQ(s.source, "shape:" + name);
    EXPECT_TRUE(build_mesh(s).usable());
  }
  EXPECT_THROW(shapes::by_name("no_such_shape"), std::exception);
}

}  // namespace meshfit
