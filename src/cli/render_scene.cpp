#include "render_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <tbb/parallel_for.h>

#include "meshfit/core/error.h"
#include "meshfit/core/palette.h"
#include "meshfit/export/deviation_ply.h"
#include "meshfit/spline/bspline_surface.h"

namespace meshfit::cli {
namespace {

using Rgb = std::array<double, 3>;

Rgb rgb(const Rgb8& c) { return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0}; }

//! A unit normal as a colour: each component from [-1, 1] to [0, 1].
Rgb normal_color(const Vec3& n) { return {0.5 + 0.5 * n.x(), 0.5 + 0.5 * n.y(), 0.5 + 0.5 * n.z()}; }

const Rgb mesh_grey{0.72, 0.74, 0.78};

void push(std::vector<double>& out, const Vec3& p) { out.insert(out.end(), {p.x(), p.y(), p.z()}); }
void push(std::vector<double>& out, const Rgb& c) { out.insert(out.end(), {c[0], c[1], c[2]}); }

void reject_deviation(RenderColor color, const char* what) {
  if (color == RenderColor::deviation)
    throw InvalidInputError(std::string("render: --color deviation needs --network (the distance of the mesh to fitted surfaces); ") + what +
                            " has no surfaces");
}

//! Triangles of `mesh`, face f's corners coloured corner_colors(f) (three colours, in the order of
//! mesh.vertices(f)).
template <class CornerColors>
void add_faces(RenderScene& scene, const SurfaceMesh& mesh, CornerColors&& corner_colors) {
  scene.positions.reserve(scene.positions.size() + 9 * mesh.n_faces());
  scene.colors.reserve(scene.colors.size() + 9 * mesh.n_faces());
  for (std::size_t i = 0; i < mesh.n_faces(); ++i) {
    const Face f(static_cast<int>(i));
    const std::array<Rgb, 3> colors = corner_colors(f);
    const auto vs = mesh.vertices(f);
    for (std::size_t k = 0; k < 3; ++k) {
      push(scene.positions, mesh.position(vs[k]));
      push(scene.colors, colors[k]);
    }
  }
}

//! add_faces with one colour per face, face_color(f).
template <class FaceColor>
auto uniform(FaceColor face_color) {
  return [face_color](Face f) {
    const Rgb c = face_color(f);
    return std::array<Rgb, 3>{c, c, c};
  };
}

//! Every patch's four sides as polylines of `cells` segments.
void add_patch_boundaries(RenderScene& scene, const PatchNetwork& network, int cells) {
  for (const BSplineSurface& s : network.patches) {
    for (int side = 0; side < 4; ++side) {
      Vec3 prev;
      for (int k = 0; k <= cells; ++k) {
        const double t = static_cast<double>(k) / cells;
        const double u = side == 0 ? s.u_min() + t * (s.u_max() - s.u_min()) : side == 2 ? s.u_max() - t * (s.u_max() - s.u_min()) : side == 1 ? s.u_max() : s.u_min();
        const double v = side == 1 ? s.v_min() + t * (s.v_max() - s.v_min()) : side == 3 ? s.v_max() - t * (s.v_max() - s.v_min()) : side == 0 ? s.v_min() : s.v_max();
        const Vec3 p = s.evaluate(u, v);
        if (k > 0) {
          push(scene.lines, prev);
          push(scene.lines, p);
        }
        prev = p;
      }
    }
  }
}

//! Grid cells a side for a surface: 4 per knot span, at least 16.
int grid_cells(const BSplineSurface& s) {
  const int spans = std::max(s.n_u() - s.degree_u(), s.n_v() - s.degree_v());
  return std::max(16, 4 * spans);
}

//! Per mesh vertex, its distance to the nearest surface of the network: every surface's control
//! net bounds it (convex hull), so surfaces are tried nearest box first and the rest skipped once
//! a box is farther than the best distance found.
std::vector<double> distances_to_network(const SurfaceMesh& mesh, const PatchNetwork& network) {
  std::vector<SurfaceProjector> projectors;
  std::vector<std::pair<Vec3, Vec3>> boxes;
  projectors.reserve(network.patches.size());
  for (const BSplineSurface& s : network.patches) {
    projectors.emplace_back(s);
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Vec3& p : s.control_points()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    boxes.emplace_back(lo, hi);
  }
  std::vector<double> distance(mesh.n_vertices(), 0.0);
  tbb::parallel_for(std::size_t{0}, mesh.n_vertices(), [&](std::size_t i) {
    const Vec3& x = mesh.position(Vertex(static_cast<int>(i)));
    std::vector<std::pair<double, std::size_t>> order(boxes.size());
    for (std::size_t p = 0; p < boxes.size(); ++p)
      order[p] = {(x - x.cwiseMax(boxes[p].first).cwiseMin(boxes[p].second)).norm(), p};
    std::sort(order.begin(), order.end());
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [bound, p] : order) {
      if (bound >= best) break;
      best = std::min(best, projectors[p].closest_point(x).distance);
    }
    distance[i] = best;
  });
  return distance;
}

}  // namespace

int legend_width(int width) { return std::max(80, width / 6); }

RenderScene mesh_scene(const SurfaceMesh& mesh, RenderColor color) {
  reject_deviation(color, "a mesh alone");
  RenderScene scene;
  add_faces(scene, mesh, uniform([&](Face f) { return color == RenderColor::normal ? normal_color(mesh.face_normal(f)) : mesh_grey; }));
  return scene;
}

RenderScene layout_scene(const PatchLayout& layout, RenderColor color) {
  reject_deviation(color, "a layout");
  const CutLayout cut = layout.cut();
  RenderScene scene;
  add_faces(scene, cut.mesh, uniform([&](Face f) {
    if (color == RenderColor::normal) return normal_color(cut.mesh.face_normal(f));
    const PatchId p = cut.face_patch[f.index()];
    return p.valid() ? rgb(patch_color(p.index(), layout.patch(p).is_triangle())) : mesh_grey;
  }));
  for (const Curve& c : layout.curves()) {
    if (!c.alive) continue;
    for (std::size_t k = 1; k < c.path.size(); ++k) {
      push(scene.lines, c.path[k - 1].position(layout.base()));
      push(scene.lines, c.path[k].position(layout.base()));
    }
  }
  return scene;
}

RenderScene network_scene(const PatchNetwork& network, const SurfaceMesh& mesh, RenderColor color, double deviation_scale) {
  RenderScene scene;
  int boundary_cells = 16;
  for (const BSplineSurface& s : network.patches) boundary_cells = std::max(boundary_cells, grid_cells(s));
  if (color == RenderColor::deviation) {
    const std::vector<double> distance = distances_to_network(mesh, network);
    double largest = 0;
    for (const double d : distance) largest = std::max(largest, d);
    const double scale = deviation_scale > 0 ? deviation_scale : largest > 0 ? largest : 1;
    add_faces(scene, mesh, [&](Face f) {
      const auto vs = mesh.vertices(f);
      std::array<Rgb, 3> colors;
      for (std::size_t k = 0; k < 3; ++k) colors[k] = rgb(deviation_color(distance[vs[k].index()], scale));
      return colors;
    });
    RenderLegend legend;
    legend.title = "mesh to surfaces";
    legend.max = scale;
    for (int k = 0; k <= 8; ++k) legend.stops.push_back(rgb(deviation_color(k / 8.0, 1.0)));
    if (largest > scale) legend.beyond = rgb(deviation_color(2.0, 1.0));
    scene.legend = std::move(legend);
    add_patch_boundaries(scene, network, boundary_cells);
    return scene;
  }
  for (std::size_t p = 0; p < network.patches.size(); ++p) {
    const BSplineSurface& s = network.patches[p];
    const int n = grid_cells(s);
    // Normals are taken a hair inside the domain so that a degenerate side (a collapsed edge, where
    // the normal is undefined) gets the limit from inside.
    const double eu = 1e-6 * (s.u_max() - s.u_min()), ev = 1e-6 * (s.v_max() - s.v_min());
    std::vector<Vec3> point((n + 1) * (n + 1)), normal((n + 1) * (n + 1));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * i / n, v = s.v_min() + (s.v_max() - s.v_min()) * j / n;
        point[i * (n + 1) + j] = s.evaluate(u, v);
        Vec3 nrm = s.normal(std::clamp(u, s.u_min() + eu, s.u_max() - eu), std::clamp(v, s.v_min() + ev, s.v_max() - ev));
        if (!(nrm.norm() > 0) || !nrm.allFinite()) nrm = Vec3::Zero();
        normal[i * (n + 1) + j] = nrm.normalized();
      }
    const Rgb patch = rgb(patch_color(p, false));
    auto corner = [&](int i, int j) {
      const std::size_t k = static_cast<std::size_t>(i * (n + 1) + j);
      push(scene.positions, point[k]);
      push(scene.normals, normal[k]);
      push(scene.colors, color == RenderColor::normal ? normal_color(normal[k]) : patch);
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        corner(i, j), corner(i + 1, j), corner(i + 1, j + 1);
        corner(i, j), corner(i + 1, j + 1), corner(i, j + 1);
      }
  }
  add_patch_boundaries(scene, network, boundary_cells);
  return scene;
}

RenderScene cad_scene(const std::vector<FaceTessellation>& faces, RenderColor color) {
  reject_deviation(color, "a CAD file");
  RenderScene scene;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const FaceTessellation& t = faces[f];
    const Rgb patch = rgb(patch_color(f, false));
    for (const auto& triangle : t.triangles)
      for (const int k : triangle) {
        const auto i = static_cast<std::size_t>(k);
        const Vec3 n = t.normals[i].norm() > 0 ? t.normals[i].normalized() : Vec3::Zero();
        push(scene.positions, t.positions[i]);
        push(scene.normals, n);
        push(scene.colors, color == RenderColor::normal ? normal_color(n) : patch);
      }
    for (const auto& [a, b] : t.boundary) {
      push(scene.lines, t.positions[static_cast<std::size_t>(a)]);
      push(scene.lines, t.positions[static_cast<std::size_t>(b)]);
    }
  }
  return scene;
}

RenderCamera fit_camera(const RenderScene& scene, RenderView view, int width, int height) {
  Vec3 eye = Vec3(1, 1, 1).normalized(), up(0, 1, 0);
  switch (view) {
    case RenderView::front: eye = Vec3(0, 0, 1); break;
    case RenderView::back: eye = Vec3(0, 0, -1); break;
    case RenderView::right: eye = Vec3(1, 0, 0); break;
    case RenderView::left: eye = Vec3(-1, 0, 0); break;
    case RenderView::top: eye = Vec3(0, 1, 0), up = Vec3(0, 0, -1); break;
    case RenderView::bottom: eye = Vec3(0, -1, 0), up = Vec3(0, 0, 1); break;
    case RenderView::iso: eye = Vec3(1, 1, 1).normalized(); break;
  }
  const Vec3 right = up.cross(eye).normalized();
  const Vec3 true_up = eye.cross(right);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  auto extend = [&](const std::vector<double>& xyz) {
    for (std::size_t k = 0; k + 2 < xyz.size(); k += 3) {
      const Vec3 p(xyz[k], xyz[k + 1], xyz[k + 2]);
      const Vec3 q(right.dot(p), true_up.dot(p), eye.dot(p));
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  };
  extend(scene.positions);
  extend(scene.lines);
  if (!(lo.x() <= hi.x())) lo = hi = Vec3::Zero();
  const Vec3 mid = 0.5 * (lo + hi);
  const double half_x = std::max(0.5 * (hi.x() - lo.x()), 1e-12), half_y = std::max(0.5 * (hi.y() - lo.y()), 1e-12);
  const double depth = std::max({hi.z() - lo.z(), hi.x() - lo.x(), hi.y() - lo.y(), 1e-9});
  const int free_width = scene.legend ? std::max(1, width - legend_width(width)) : width;
  // World units per pixel so that the rectangle spans 90 % of the free part's tighter dimension.
  const double unit = std::max(2 * half_x / (0.9 * free_width), 2 * half_y / (0.9 * height));
  RenderCamera cam;
  const Vec3 target = mid.x() * right + mid.y() * true_up + mid.z() * eye;
  const Vec3 position = target + (0.5 * (hi.z() - lo.z()) + depth) * eye;
  cam.position = {position.x(), position.y(), position.z()};
  cam.target = {target.x(), target.y(), target.z()};
  cam.up = {true_up.x(), true_up.y(), true_up.z()};
  cam.left = -0.5 * free_width * unit;
  cam.right = cam.left + width * unit;
  cam.bottom = -0.5 * height * unit;
  cam.top = 0.5 * height * unit;
  cam.near = 0.5 * depth;
  cam.far = 2.5 * depth + (hi.z() - lo.z());
  return cam;
}

}  // namespace meshfit::cli
