// The dual of the tiles: valid layouts on meshes made in code, with the Euler characteristic of
// the patch complex (corners - curves + patches) equal to the surface's.

#include "meshfit/layout/rough_layout.h"

#include <gtest/gtest.h>

#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/mesh_info.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/segmentation/grow_tiles.h"

namespace meshfit {
namespace {

struct Built {
  std::shared_ptr<const SurfaceMesh> mesh;
  TilePartition tiles;
  RoughLayout rough;
};

Built build(const PolygonSoup& soup, const RoughLayoutOptions& options = {}) {
  Built b;
  b.mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(soup).mesh);
  b.tiles = grow_tiles(*b.mesh);
  b.rough = build_rough_layout(b.mesh, b.tiles, options);
  return b;
}

void expect_valid_dual(const Built& b, bool smooth = true) {
  const PatchLayout& layout = b.rough.layout;
  const auto violations = validate_layout(layout);
  for (const auto& v : violations) ADD_FAILURE() << v.message;
  // The patch complex has the topology of the surface: V - E + F summed over components.
  const MeshInfo info = compute_mesh_info(*b.mesh);
  long chi = 0;
  for (const auto& c : info.components) chi += c.euler_characteristic;
  const long layout_chi = static_cast<long>(layout.n_alive_corners()) - static_cast<long>(layout.n_alive_curves()) +
                          static_cast<long>(layout.n_alive_patches());
  EXPECT_EQ(layout_chi, chi);
  // One corner per tile, every patch a triangle or a quad.
  EXPECT_EQ(layout.n_alive_corners(), b.tiles.n_tiles());
  const RoughLayoutReport& r = b.rough.report;
  EXPECT_EQ(r.triangles + r.quads, layout.n_alive_patches());
  for (const Patch& p : layout.patches()) EXPECT_TRUE(p.is_triangle() || p.is_quad());
  std::size_t interior = 0;
  for (const Curve& k : layout.curves()) interior += k.on_mesh_boundary() ? 0 : 1;
  EXPECT_EQ(r.smoothed + r.smoothing_fallbacks, smooth ? interior : 0u);
  EXPECT_EQ(r.fallback_reasons.size(), r.smoothing_fallbacks);
  for (double ratio : r.length_ratios) EXPECT_LE(ratio, 1.2);
}

}  // namespace

TEST(RoughLayout, closed_surfaces_of_genus_0_1_2) {
  for (const PolygonSoup& soup : {shapes::icosphere(3), shapes::torus(48, 16), shapes::holed_plate(2, 3)}) {
    SCOPED_TRACE(soup.source);
    expect_valid_dual(build(soup));
  }
}

TEST(RoughLayout, open_surfaces_use_the_boundary_as_curves) {
  const auto wave = [](double x, double y) { return 0.2 * std::sin(3 * x) * std::cos(2 * y); };
  for (const PolygonSoup& soup : {shapes::plane_grid(24, 24), shapes::height_field(30, 20, wave), shapes::open_cylinder(40, 20)}) {
    SCOPED_TRACE(soup.source);
    const Built b = build(soup);
    expect_valid_dual(b);
    std::size_t boundary_curves = 0;
    for (const Curve& k : b.rough.layout.curves()) boundary_curves += k.on_mesh_boundary() ? 1 : 0;
    EXPECT_GT(boundary_curves, 0u);
  }
}

TEST(RoughLayout, several_components) {
  expect_valid_dual(build(shapes::disjoint_union({shapes::icosphere(2), shapes::torus(40, 12)})));
}

TEST(RoughLayout, unsmoothed_layout_is_valid_too) {
  RoughLayoutOptions o;
  o.smooth = false;
  const Built b = build(shapes::torus(48, 16), o);
  expect_valid_dual(b, false);
  EXPECT_EQ(b.rough.report.smoothed, 0u);
}

TEST(RoughLayout, smoothing_straightens_curves_on_a_sphere) {
  // On a sphere a smoothed curve is an arc of a plane section: every point lies on the plane of its
  // ends and one more point; check that most curves were smoothed and their points are coplanar.
  const Built b = build(shapes::icosphere(4));
  expect_valid_dual(b);
  EXPECT_GT(b.rough.report.smoothed, b.rough.report.smoothing_fallbacks);
  ASSERT_EQ(b.rough.report.smoothed_curves.size(), b.rough.report.smoothed);
  // Edge points of a smoothed curve lie exactly on one plane with its ends; points the cut snaps onto
  // a nearby vertex (within 2% of an edge) lie close to it.
  double mean_edge = 0;
  for (std::size_t e = 0; e < b.mesh->n_edges(); ++e) {
    const Halfedge h = b.mesh->halfedge(Edge(e));
    mean_edge += (b.mesh->position(b.mesh->to_vertex(h)) - b.mesh->position(b.mesh->from_vertex(h))).norm();
  }
  mean_edge /= static_cast<double>(b.mesh->n_edges());
  for (CurveId k : b.rough.report.smoothed_curves) {
    const auto& path = b.rough.layout.curve(k).path;
    const Vec3 a = path.front().position(*b.mesh), e = path.back().position(*b.mesh);
    Vec3 far = a;
    double best = -1;
    for (const SurfacePoint& p : path) {
      if (p.is_vertex()) continue;
      const Vec3 q = p.position(*b.mesh);
      const double d = (q - a).cross(e - a).norm();
      if (d > best) best = d, far = q;
    }
    if (best <= 0) continue;
    const Vec3 n = (e - a).cross(far - a).normalized();
    for (const SurfacePoint& p : path)
      EXPECT_NEAR((p.position(*b.mesh) - a).dot(n), 0.0, p.is_vertex() ? 0.05 * mean_edge : 1e-9) << "curve " << k.value();
  }
}

TEST(RoughLayout, same_input_same_layout) {
  const Built a = build(shapes::holed_plate(2, 3));
  const Built b = build(shapes::holed_plate(2, 3));
  EXPECT_EQ(layout_to_json(a.rough.layout).dump(), layout_to_json(b.rough.layout).dump());
}

}  // namespace meshfit
