#include "fit_test_meshes.h"

#include <array>
#include <map>

namespace meshfit::test {

TestNetwork grid_network(int nx, int ny, int px, int py, const std::function<double(double, double)>& height) {
  std::vector<Vec3> pos;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = static_cast<double>(i) / nx, y = static_cast<double>(j) / ny;
      pos.emplace_back(x, y, height ? height(x, y) : 0.0);
    }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  std::vector<std::array<std::int32_t, 3>> tris;
  std::vector<PatchId> face_patch;
  const int cx = nx / px, cy = ny / py;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const PatchId p((i / cx) + px * (j / cy));
      tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      face_patch.push_back(p);
      face_patch.push_back(p);
    }
  std::vector<std::array<std::vector<Vertex>, 4>> sides;
  for (int pj = 0; pj < py; ++pj)
    for (int pi = 0; pi < px; ++pi) {
      const int i0 = pi * cx, i1 = i0 + cx, j0 = pj * cy, j1 = j0 + cy;
      std::array<std::vector<Vertex>, 4> s;
      for (int i = i0; i <= i1; ++i) s[0].emplace_back(id(i, j0));
      for (int j = j0; j <= j1; ++j) s[1].emplace_back(id(i1, j));
      for (int i = i1; i >= i0; --i) s[2].emplace_back(id(i, j1));
      for (int j = j1; j >= j0; --j) s[3].emplace_back(id(i0, j));
      sides.push_back(s);
    }
  TestNetwork net{SurfaceMesh::from_triangles(pos, tris), {}};
  net.input = fit_input_from_side_chains(std::move(face_patch), sides);
  return net;
}

namespace {

struct CubeFace {
  std::array<int, 3> origin, e1, e2;  // in units of k; e1 x e2 points outward
};

const std::array<CubeFace, 6> cube_faces = {{
    {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  // +x
    {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}},  // -x
    {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  // +y
    {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},  // -y
    {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  // +z
    {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}},  // -z
}};

struct CubeMesh {
  SurfaceMesh mesh;
  std::vector<std::array<std::vector<Vertex>, 4>> sides;  // per cube face
  std::vector<PatchId> face_patch;                       // cube face index per triangle
};

CubeMesh cube_mesh(int k, bool sphere, double scale, bool skip_bottom) {
  std::map<std::array<int, 3>, std::int32_t> index;
  std::vector<Vec3> pos;
  auto vertex = [&](const std::array<int, 3>& c) {
    auto [it, inserted] = index.try_emplace(c, static_cast<std::int32_t>(pos.size()));
    if (inserted) {
      Vec3 x(2.0 * c[0] / k - 1, 2.0 * c[1] / k - 1, 2.0 * c[2] / k - 1);
      if (sphere) x.normalize();
      pos.push_back(scale * x);
    }
    return it->second;
  };
  CubeMesh cm;
  std::vector<std::array<std::int32_t, 3>> tris;
  for (std::size_t f = 0; f < 6; ++f) {
    const CubeFace& cf = cube_faces[f];
    auto at = [&](int s, int t) {
      std::array<int, 3> c{};
      for (int d = 0; d < 3; ++d) c[static_cast<std::size_t>(d)] = cf.origin[static_cast<std::size_t>(d)] * k + s * cf.e1[static_cast<std::size_t>(d)] + t * cf.e2[static_cast<std::size_t>(d)];
      return vertex(c);
    };
    std::array<std::vector<Vertex>, 4> s;
    for (int i = 0; i <= k; ++i) s[0].emplace_back(at(i, 0));
    for (int i = 0; i <= k; ++i) s[1].emplace_back(at(k, i));
    for (int i = k; i >= 0; --i) s[2].emplace_back(at(i, k));
    for (int i = k; i >= 0; --i) s[3].emplace_back(at(0, i));
    cm.sides.push_back(s);
    if (skip_bottom && f == 5) continue;
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) {
        tris.push_back({at(a, b), at(a + 1, b), at(a + 1, b + 1)});
        tris.push_back({at(a, b), at(a + 1, b + 1), at(a, b + 1)});
        cm.face_patch.push_back(PatchId(f));
        cm.face_patch.push_back(PatchId(f));
      }
  }
  cm.mesh = SurfaceMesh::from_triangles(pos, tris);
  return cm;
}

}  // namespace

TestNetwork cube_network(int k, bool sphere, double scale) {
  CubeMesh cm = cube_mesh(k, sphere, scale, false);
  TestNetwork net{std::move(cm.mesh), {}};
  net.input = fit_input_from_side_chains(std::move(cm.face_patch), cm.sides);
  return net;
}

TestNetwork open_box_patch(int k) {
  CubeMesh cm = cube_mesh(k, true, 1.0, true);
  // The box's boundary is the missing face's loop walked the other way.
  const auto& bottom = cm.sides[5];
  std::array<std::vector<Vertex>, 4> s;
  for (int i = 0; i < 4; ++i) s[static_cast<std::size_t>(i)].assign(bottom[static_cast<std::size_t>(3 - i)].rbegin(), bottom[static_cast<std::size_t>(3 - i)].rend());
  std::vector<PatchId> face_patch(cm.face_patch.size(), PatchId(0));
  TestNetwork net{std::move(cm.mesh), {}};
  net.input = fit_input_from_side_chains(std::move(face_patch), {s});
  return net;
}

}  // namespace meshfit::test
