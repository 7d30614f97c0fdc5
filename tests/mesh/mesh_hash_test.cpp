#include "meshfit/mesh/mesh_hash.h"

#include <gtest/gtest.h>

#include <cmath>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {

SurfaceMesh from(const PolygonSoup& soup) { return build_mesh_or_throw(soup).mesh; }

}  // namespace

TEST(MeshHash, is_sixteen_hex_digits_and_repeatable) {
  const std::string a = mesh_hash(from(shapes::icosphere(2))), b = mesh_hash(from(shapes::icosphere(2)));
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), 16u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos) << a;
}

TEST(MeshHash, any_change_changes_it) {
  const SurfaceMesh m = from(shapes::plane_grid(4, 4));
  const std::string h = mesh_hash(m);
  // One coordinate by one ulp.
  std::vector<Vec3> positions(m.positions().begin(), m.positions().end());
  std::vector<std::array<std::int32_t, 3>> triangles(m.triangles().begin(), m.triangles().end());
  positions[7].x() = std::nextafter(positions[7].x(), 2.0);
  EXPECT_NE(mesh_hash(SurfaceMesh::from_triangles(positions, triangles)), h);
  // The same triangles in another order, or rotated, are another mesh for a layout (ids change).
  positions[7] = m.position(Vertex(7));
  EXPECT_EQ(mesh_hash(SurfaceMesh::from_triangles(positions, triangles)), h);
  std::swap(triangles[0], triangles[1]);
  EXPECT_NE(mesh_hash(SurfaceMesh::from_triangles(positions, triangles)), h);
  std::swap(triangles[0], triangles[1]);
  std::rotate(triangles[3].begin(), triangles[3].begin() + 1, triangles[3].end());
  EXPECT_NE(mesh_hash(SurfaceMesh::from_triangles(positions, triangles)), h);
  // Other shapes.
  EXPECT_NE(mesh_hash(from(shapes::plane_grid(4, 5))), h);
}

TEST(MeshHash, matches_fnv1a_of_the_documented_bytes) {
  // One triangle: counts (8 bytes each), 9 doubles, 3 int32, all little-endian.
  const SurfaceMesh m = SurfaceMesh::from_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, {{0, 1, 2}});
  std::vector<unsigned char> bytes;
  auto put = [&](std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes.push_back(static_cast<unsigned char>(v >> (8 * i)));
  };
  put(3, 8);
  put(1, 8);
  for (double d : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0}) put(std::bit_cast<std::uint64_t>(d), 8);
  for (std::uint64_t v : {0, 1, 2}) put(v, 4);
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
  EXPECT_EQ(mesh_hash_value(m), h);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  EXPECT_EQ(mesh_hash(m), hex);
}

}  // namespace meshfit
