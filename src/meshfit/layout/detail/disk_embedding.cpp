#include "meshfit/layout/detail/disk_embedding.h"

#include <cmath>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "meshfit/layout/plane_walk.h"

namespace meshfit::detail {

DiskEmbedding::DiskEmbedding(const SurfaceMesh& mesh)
    : m_(mesh), uv_(mesh.n_vertices(), Vec2::Zero()), in_region_(mesh.n_vertices(), 0), slot_(mesh.n_vertices(), -1) {}

Vec2 DiskEmbedding::uv(const SurfacePoint& p) const {
  if (p.is_vertex()) return uv_[p.vertex.index()];
  return (1 - p.t) * uv_[m_.from_vertex(p.halfedge).index()] + p.t * uv_[m_.to_vertex(p.halfedge).index()];
}

bool DiskEmbedding::embed(const std::vector<Face>& faces, const std::function<bool(Face)>& inside) {
  for (Vertex v : vertices_) {
    in_region_[v.index()] = 0;
    slot_[v.index()] = -1;
  }
  vertices_.clear();
  inner_.clear();
  auto inside_h = [&](Halfedge h) { return h.valid() && inside(m_.face(h)); };
  Halfedge start;
  for (Face f : faces)
    for (int i = 0; i < 3; ++i) {
      const Halfedge h = m_.halfedge(f, i);
      if (!in_region_[m_.from_vertex(h).index()]) {
        in_region_[m_.from_vertex(h).index()] = 1;
        vertices_.push_back(m_.from_vertex(h));
      }
      if (!start.valid() && !inside_h(m_.opposite(h))) start = h;
    }
  if (!start.valid()) return false;
  // The boundary loop, with the region on its left.
  std::vector<Vertex> loop;
  Halfedge h = start;
  do {
    loop.push_back(m_.from_vertex(h));
    Halfedge g = m_.next(h);
    while (inside_h(m_.opposite(g))) g = m_.next(m_.opposite(g));
    h = g;
    if (loop.size() > vertices_.size()) return false;
  } while (h != start);
  double total = 0;
  std::vector<double> acc = {0};
  for (std::size_t i = 0; i < loop.size(); ++i) {
    total += (m_.position(loop[(i + 1) % loop.size()]) - m_.position(loop[i])).norm();
    acc.push_back(total);
  }
  for (std::size_t i = 0; i < loop.size(); ++i) {
    if (slot_[loop[i].index()] != -1) return false;  // the loop passes a vertex twice
    slot_[loop[i].index()] = -2;
    const double a = 2 * 3.14159265358979323846 * acc[i] / total;
    uv_[loop[i].index()] = Vec2(std::cos(a), std::sin(a));
  }
  for (Vertex v : vertices_)
    if (slot_[v.index()] == -1) {
      slot_[v.index()] = static_cast<std::int32_t>(inner_.size());
      inner_.push_back(v);
    }
  if (inner_.empty()) return true;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(inner_.size()), 2);
  for (std::size_t i = 0; i < inner_.size(); ++i) {
    double degree = 0;
    m_.for_each_outgoing(inner_[i], [&](Halfedge g) {
      const Vertex w = m_.to_vertex(g);
      degree += 1;
      if (slot_[w.index()] >= 0) triplets.emplace_back(static_cast<int>(i), slot_[w.index()], -1.0);
      else rhs.row(static_cast<Eigen::Index>(i)) += uv_[w.index()].transpose();
    });
    triplets.emplace_back(static_cast<int>(i), static_cast<int>(i), degree);
  }
  Eigen::SparseMatrix<double> a(static_cast<Eigen::Index>(inner_.size()), static_cast<Eigen::Index>(inner_.size()));
  a.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::MatrixXd x = solver.solve(rhs);
  for (std::size_t i = 0; i < inner_.size(); ++i) uv_[inner_[i].index()] = x.row(static_cast<Eigen::Index>(i)).transpose();
  return true;
}

std::vector<SurfacePoint> DiskEmbedding::trace(Vertex from, const SurfacePoint& to, const std::function<bool(Face)>& allowed) const {
  const Vec2 p = uv_[from.index()], q = uv(to);
  const Vec2 d = q - p;
  const double tol = 1e-12 * d.norm();
  auto value = [&](Vertex v) {
    if (!in_region_[v.index()]) return 1.0;
    if (v == from || (to.is_vertex() && v == to.vertex)) return 0.0;
    const Vec2 w = uv_[v.index()] - p;
    const double c = d.x() * w.y() - d.y() * w.x();
    return std::abs(c) <= tol ? 0.0 : c;
  };
  PlaneWalkOptions o;
  o.allowed = allowed;
  return walk_zero_set(m_, from, to, value, o).points;
}

}  // namespace meshfit::detail
