#include "meshfit/mesh/shapes.h"

#include <array>
#include <cmath>
#include <map>
#include <numbers>

#include "meshfit/core/error.h"

namespace meshfit::shapes {
namespace {

void add_tri(PolygonSoup& s, std::int64_t a, std::int64_t b, std::int64_t c) {
  const std::int64_t f[3] = {a, b, c};
  s.add_face(f);
}

// Two triangles of the quad a b c d (counter-clockwise).
void add_quad(PolygonSoup& s, std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
  add_tri(s, a, b, c);
  add_tri(s, a, c, d);
}

PolygonSoup named(const std::string& name) {
  PolygonSoup s;
  s.source = "shape:" + name;
  s.format = MeshFormat::generated;
  return s;
}

}  // namespace

PolygonSoup height_field(int nx, int ny, const std::function<double(double, double)>& height) {
  if (nx < 1 || ny < 1) throw InvalidInputError("shape: a grid needs at least 1x1 cells");
  PolygonSoup s = named("height_field");
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = static_cast<double>(i) / nx, y = static_cast<double>(j) / ny;
      s.positions.emplace_back(x, y, height ? height(x, y) : 0.0);
    }
  auto id = [&](int i, int j) { return static_cast<std::int64_t>(j) * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) add_quad(s, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return s;
}

PolygonSoup plane_grid(int nx, int ny) {
  PolygonSoup s = height_field(nx, ny, nullptr);
  s.source = "shape:plane_grid";
  return s;
}

PolygonSoup icosphere(int level) {
  if (level < 0 || level > 10) throw InvalidInputError("shape: icosphere level must be in 0..10");
  PolygonSoup s = named("icosphere");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::array<Vec3, 12> v0 = {Vec3(-1, t, 0), Vec3(1, t, 0),  Vec3(-1, -t, 0), Vec3(1, -t, 0),
                                   Vec3(0, -1, t), Vec3(0, 1, t),  Vec3(0, -1, -t), Vec3(0, 1, -t),
                                   Vec3(t, 0, -1), Vec3(t, 0, 1),  Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  std::vector<std::array<std::int64_t, 3>> faces = {
      {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
      {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},   {4, 9, 5}, {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (const Vec3& p : v0) s.positions.push_back(p.normalized());
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> midpoint;
    auto mid = [&](std::int64_t a, std::int64_t b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.try_emplace({key.first, key.second}, static_cast<std::int64_t>(s.positions.size()));
      if (inserted)
        s.positions.push_back((s.positions[static_cast<std::size_t>(a)] + s.positions[static_cast<std::size_t>(b)]).normalized());
      return it->second;
    };
    std::vector<std::array<std::int64_t, 3>> next;
    next.reserve(4 * faces.size());
    for (const auto& f : faces) {
      const auto ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces = std::move(next);
  }
  for (const auto& f : faces) add_tri(s, f[0], f[1], f[2]);
  return s;
}

PolygonSoup perforated_sphere(int level, int spacing, std::uint64_t seed) {
  if (spacing < 3) throw InvalidInputError("shape: the holes of a perforated sphere need a spacing of at least 3 edges");
  const PolygonSoup sphere = icosphere(level);
  const std::size_t nv = sphere.positions.size(), nf = sphere.n_faces();
  std::vector<std::vector<std::int64_t>> adjacent(nv);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto face = sphere.face(f);
    for (std::size_t i = 0; i < 3; ++i) adjacent[static_cast<std::size_t>(face[i])].push_back(face[(i + 1) % 3]);
  }
  std::vector<std::size_t> order(nv);
  for (std::size_t v = 0; v < nv; ++v) order[v] = v;
  std::uint64_t state = seed;
  auto next = [&] {  // splitmix64
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  for (std::size_t i = nv; i > 1; --i) std::swap(order[i - 1], order[next() % i]);
  std::vector<char> blocked(nv, 0), hole(nv, 0);
  std::vector<std::size_t> seen(nv, nv);  // the hole whose rings last reached the vertex
  for (const std::size_t v : order) {
    if (blocked[v]) continue;
    hole[v] = 1;
    // Block every vertex fewer than `spacing` edges away.
    std::vector<std::size_t> front{v};
    blocked[v] = 1;
    seen[v] = v;
    for (int ring = 1; ring < spacing; ++ring) {
      std::vector<std::size_t> next_front;
      for (const std::size_t u : front)
        for (const std::int64_t w : adjacent[u]) {
          const auto wu = static_cast<std::size_t>(w);
          if (seen[wu] == v) continue;
          seen[wu] = v;
          blocked[wu] = 1;
          next_front.push_back(wu);
        }
      front = std::move(next_front);
    }
  }
  PolygonSoup s = named("perforated_sphere");
  std::vector<std::int64_t> index(nv, -1);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto face = sphere.face(f);
    if (hole[static_cast<std::size_t>(face[0])] || hole[static_cast<std::size_t>(face[1])] || hole[static_cast<std::size_t>(face[2])]) continue;
    std::array<std::int64_t, 3> t{};
    for (std::size_t i = 0; i < 3; ++i) {
      auto& k = index[static_cast<std::size_t>(face[i])];
      if (k < 0) {
        k = static_cast<std::int64_t>(s.positions.size());
        s.positions.push_back(sphere.positions[static_cast<std::size_t>(face[i])]);
      }
      t[i] = k;
    }
    add_tri(s, t[0], t[1], t[2]);
  }
  return s;
}

PolygonSoup open_cylinder(int n_around, int n_along, double height) {
  if (n_around < 3 || n_along < 1) throw InvalidInputError("shape: a cylinder needs n_around >= 3 and n_along >= 1");
  PolygonSoup s = named("open_cylinder");
  for (int j = 0; j <= n_along; ++j)
    for (int i = 0; i < n_around; ++i) {
      const double a = 2 * std::numbers::pi * i / n_around;
      s.positions.emplace_back(std::cos(a), std::sin(a), height * j / n_along);
    }
  auto id = [&](int i, int j) { return static_cast<std::int64_t>(j) * n_around + (i % n_around); };
  for (int j = 0; j < n_along; ++j)
    for (int i = 0; i < n_around; ++i) add_quad(s, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return s;
}

PolygonSoup torus(int n_major, int n_minor, double major_radius, double minor_radius) {
  if (n_major < 3 || n_minor < 3) throw InvalidInputError("shape: a torus needs at least 3x3 cells");
  PolygonSoup s = named("torus");
  for (int j = 0; j < n_minor; ++j)
    for (int i = 0; i < n_major; ++i) {
      const double u = 2 * std::numbers::pi * i / n_major, v = 2 * std::numbers::pi * j / n_minor;
      const double r = major_radius + minor_radius * std::cos(v);
      s.positions.emplace_back(r * std::cos(u), r * std::sin(u), minor_radius * std::sin(v));
    }
  auto id = [&](int i, int j) { return static_cast<std::int64_t>(j % n_minor) * n_major + (i % n_major); };
  for (int j = 0; j < n_minor; ++j)
    for (int i = 0; i < n_major; ++i) add_quad(s, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return s;
}

PolygonSoup holed_plate(int genus, int resolution) {
  if (genus < 0 || genus > 50 || resolution < 1 || resolution > 64)
    throw InvalidInputError("shape: holed_plate needs genus in 0..50 and resolution in 1..64");
  PolygonSoup s = named("holed_plate");
  const int r = resolution;
  // Coarse layout: cells (2*genus+1) x 3, the holes at the odd cells of the middle row.
  const int cx = 2 * genus + 1, cy = 3;
  const int nx = cx * r, ny = cy * r;  // fine cells
  auto solid = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx || j >= ny) return false;
    const int ci = i / r, cj = j / r;
    return !(cj == 1 && ci % 2 == 1);
  };
  // Surface points keyed by fine grid point (i, j) and layer k in 0..r (0 bottom, r top).
  std::map<std::array<int, 3>, std::int64_t> index;
  auto point = [&](int i, int j, int k) {
    auto [it, inserted] = index.try_emplace({i, j, k}, static_cast<std::int64_t>(s.positions.size()));
    if (inserted) s.positions.emplace_back(static_cast<double>(i) / r, static_cast<double>(j) / r, 0.5 * k / r);
    return it->second;
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (!solid(i, j)) continue;
      add_quad(s, point(i, j, r), point(i + 1, j, r), point(i + 1, j + 1, r), point(i, j + 1, r));  // top, +z
      add_quad(s, point(i, j, 0), point(i, j + 1, 0), point(i + 1, j + 1, 0), point(i + 1, j, 0));  // bottom, -z
      // Walls towards empty neighbours, outward normal pointing to the neighbour.
      for (int k = 0; k < r; ++k) {
        if (!solid(i, j - 1)) add_quad(s, point(i, j, k), point(i + 1, j, k), point(i + 1, j, k + 1), point(i, j, k + 1));
        if (!solid(i + 1, j)) add_quad(s, point(i + 1, j, k), point(i + 1, j + 1, k), point(i + 1, j + 1, k + 1), point(i + 1, j, k + 1));
        if (!solid(i, j + 1)) add_quad(s, point(i + 1, j + 1, k), point(i, j + 1, k), point(i, j + 1, k + 1), point(i + 1, j + 1, k + 1));
        if (!solid(i - 1, j)) add_quad(s, point(i, j + 1, k), point(i, j, k), point(i, j, k + 1), point(i, j + 1, k + 1));
      }
    }
  return s;
}

PolygonSoup disjoint_union(const std::vector<PolygonSoup>& parts) {
  PolygonSoup s = named("disjoint_union");
  double x_offset = 0;
  for (const PolygonSoup& part : parts) {
    if (part.positions.empty()) continue;
    double lo = part.positions[0].x(), hi = lo;
    for (const Vec3& p : part.positions) {
      lo = std::min(lo, p.x());
      hi = std::max(hi, p.x());
    }
    const auto base = static_cast<std::int64_t>(s.positions.size());
    const double shift = x_offset - lo;
    for (const Vec3& p : part.positions) s.positions.emplace_back(p.x() + shift, p.y(), p.z());
    for (std::size_t f = 0; f < part.n_faces(); ++f) {
      std::vector<std::int64_t> face(part.face(f).begin(), part.face(f).end());
      for (auto& v : face) v += base;
      s.add_face(face);
    }
    x_offset += (hi - lo) + 0.5 * std::max(1.0, hi - lo);
  }
  return s;
}

std::vector<std::pair<std::string, std::string>> catalogue() {
  return {{"plane", "unit square, 32x32 cells (disk)"},
          {"height_field", "wavy height field over the unit square, 48x48 cells (disk)"},
          {"icosphere", "unit sphere, icosahedron subdivided 4 times (genus 0)"},
          {"cylinder", "open cylinder, 48 around x 24 along (two boundary loops)"},
          {"perforated_sphere", "icosphere (4 subdivisions) with 54 holes of 5 or 6 edges, 6 edges apart (genus 0)"},
          {"torus", "torus 64 x 24 (genus 1)"},
          {"genus2", "thick plate with two holes, resolution 4 (genus 2)"},
          {"two_spheres", "two icospheres (two components)"}};
}

PolygonSoup by_name(const std::string& name) {
  PolygonSoup s;
  if (name == "plane") s = plane_grid(32, 32);
  else if (name == "height_field")
    s = height_field(48, 48, [](double x, double y) { return 0.1 * std::sin(2 * std::numbers::pi * x) * std::cos(std::numbers::pi * y); });
  else if (name == "icosphere") s = icosphere(4);
  else if (name == "cylinder") s = open_cylinder(48, 24);
  else if (name == "perforated_sphere") s = perforated_sphere(4, 6, 2);
  else if (name == "torus") s = torus(64, 24);
  else if (name == "genus2") s = holed_plate(2, 4);
  else if (name == "two_spheres") s = disjoint_union({icosphere(3), icosphere(3)});
  else {
    std::string known;
    for (const auto& [n, d] : catalogue()) known += (known.empty() ? "" : ", ") + n;
    throw InvalidInputError("shape:" + name + ": unknown shape (known: " + known + ")");
  }
  s.source = "shape:" + name;
  return s;
}

}  // namespace meshfit::shapes
