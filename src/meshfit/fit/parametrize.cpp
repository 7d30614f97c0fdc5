#include "meshfit/fit/parametrize.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"
#include "meshfit/fit/linear_solver.h"
#include "meshfit/fit/multilevel_solver.h"
#include "meshfit/fit/parallel_rows.h"
#include "meshfit/fit/vertex_index.h"

namespace meshfit {

const char* parametrization_name(Parametrization method) {
  switch (method) {
    case Parametrization::coons: return "coons";
    case Parametrization::harmonic: return "harmonic";
    case Parametrization::automatic: break;
  }
  return "auto";
}

std::optional<Parametrization> parse_parametrization(std::string_view name) {
  for (const Parametrization m : {Parametrization::coons, Parametrization::harmonic, Parametrization::automatic})
    if (name == parametrization_name(m)) return m;
  return std::nullopt;
}

std::vector<double> arc_length_parameters(const SurfaceMesh& mesh, const std::vector<Vertex>& chain) {
  std::vector<double> t(chain.size(), 0.0);
  if (chain.size() < 2) return t;
  for (std::size_t i = 1; i < chain.size(); ++i) t[i] = t[i - 1] + (mesh.position(chain[i]) - mesh.position(chain[i - 1])).norm();
  const double total = t.back();
  for (std::size_t i = 1; i + 1 < chain.size(); ++i)
    t[i] = total > 0 ? t[i] / total : static_cast<double>(i) / static_cast<double>(chain.size() - 1);
  t.back() = 1.0;
  return t;
}

Vec2 side_to_square(int k, double s) {
  switch (k) {
    case 0: return {s, 0.0};
    case 1: return {1.0, s};
    case 2: return {1.0 - s, 1.0};
    default: return {0.0, 1.0 - s};
  }
}

PatchDisk patch_disk(const SurfaceMesh& mesh, const FitInput& input, std::size_t p) {
  std::vector<Face> faces;
  for (std::size_t f = 0; f < input.face_patch.size(); ++f)
    if (input.face_patch[f].index() == p) faces.emplace_back(f);
  return patch_disk(mesh, input, p, std::move(faces));
}

PatchDisk patch_disk(const SurfaceMesh& mesh, const FitInput& input, std::size_t p, std::vector<Face> faces) {
  PatchDisk disk;
  disk.faces = std::move(faces);
  // The loop is simple (validate_fit_input): each side's chain without its end vertex.
  for (int k = 0; k < 4; ++k) {
    const std::vector<Vertex> chain = side_vertices(input, p, k);
    disk.corners[static_cast<std::size_t>(k)] = disk.vertices.size();
    disk.vertices.insert(disk.vertices.end(), chain.begin(), chain.end() - 1);
  }
  disk.n_boundary = disk.vertices.size();
  // Each vertex once, from the face of its first outgoing halfedge, unless that face is another
  // patch's (then from every face: the vertex is not enclosed, which the check below reports). The
  // faces in fixed chunks on all cores (isolated: no other patch's work, with its per-thread
  // vertex index, is taken up meanwhile), joined in order; then sorted, so the result does not
  // depend on the chunks.
  const std::size_t n_faces = disk.faces.size();
  const std::size_t n_chunks = std::clamp<std::size_t>(n_faces / 4096, 1, 16);
  std::vector<std::vector<Vertex>> found(n_chunks);
  std::vector<Vertex> interior;
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(std::size_t{0}, n_chunks, [&](std::size_t c) {
      for (std::size_t k = n_faces * c / n_chunks; k < n_faces * (c + 1) / n_chunks; ++k) {
        const Face f = disk.faces[k];
        for (const Vertex v : mesh.vertices(f)) {
          const Face home = mesh.face(mesh.vertex_halfedge(v));
          if (home == f || input.face_patch[home.index()].index() != p) found[c].push_back(v);
        }
      }
    });
  });
  {
    std::size_t total = 0;
    for (const auto& part : found) total += part.size();
    interior.reserve(total);
    const detail::VertexIndex boundary(mesh.n_vertices(), disk.vertices);
    for (const auto& part : found)
      for (const Vertex v : part)
        if (!boundary.contains(v)) interior.push_back(v);
  }
  std::sort(interior.begin(), interior.end());
  interior.erase(std::unique(interior.begin(), interior.end()), interior.end());
  std::vector<char> enclosed(interior.size(), 1);
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, interior.size(), 2048), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t k = range.begin(); k < range.end(); ++k) {
        const Vertex v = interior[k];
        bool inside = !mesh.is_boundary(v);
        mesh.for_each_outgoing(v, [&](Halfedge h) {
          if (input.face_patch[mesh.face(h).index()].index() != p) inside = false;
        });
        enclosed[k] = inside ? 1 : 0;
      }
    });
  });
  for (std::size_t k = 0; k < interior.size(); ++k) {
    if (!enclosed[k]) {
      std::ostringstream m;
      m << "fit input: vertex " << interior[k].value() << " of patch " << p
        << " is not on the patch's sides but touches another patch or the mesh boundary";
      throw TopologyError(m.str());
    }
    disk.vertices.push_back(interior[k]);
  }
  return disk;
}

namespace {

//! count_flipped_faces with the disk's vertex index in hand (a VertexIndex is one per thread).
std::size_t count_flipped_faces(const SurfaceMesh& mesh, const PatchDisk& disk, const std::vector<Vec2>& uv,
                                const detail::VertexIndex& index) {
  std::size_t flipped = 0;
  for (const Face f : disk.faces) {
    const auto vs = mesh.vertices(f);
    const Vec2& a = uv[static_cast<std::size_t>(index[vs[0]])];
    const Vec2& b = uv[static_cast<std::size_t>(index[vs[1]])];
    const Vec2& c = uv[static_cast<std::size_t>(index[vs[2]])];
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    // A face whose three vertices are all on the boundary may lie on one side of the square, so its
    // triangle is a segment by construction: not a fold unless it is reversed.
    const auto nb = static_cast<std::int32_t>(disk.n_boundary);
    const bool on_boundary = index[vs[0]] < nb && index[vs[1]] < nb && index[vs[2]] < nb;
    if (on_boundary ? area2 < 0 : !(area2 > 0)) ++flipped;
  }
  return flipped;
}

}  // namespace

std::size_t count_flipped_faces(const SurfaceMesh& mesh, const PatchDisk& disk, const std::vector<Vec2>& uv) {
  const detail::VertexIndex index(mesh.n_vertices(), disk.vertices);
  return count_flipped_faces(mesh, disk, uv, index);
}

namespace {

//! A side's polyline with its arc-length parameters s (increasing from 0 to 1).
struct Polyline {
  std::vector<double> s;
  std::vector<Vec3> p;
  //! bucket[b] = upper_bound(s, b / B) for B = bucket.size() uniform buckets of [0,1]: a start
  //! near the segment holding x, instead of a binary search on every evaluation.
  std::vector<std::size_t> bucket;

  //! Fills `bucket` (after s).
  void index() {
    const std::size_t n_buckets = 2 * s.size();
    bucket.resize(n_buckets);
    for (std::size_t b = 0; b < n_buckets; ++b)
      bucket[b] = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), static_cast<double>(b) / static_cast<double>(n_buckets)) - s.begin());
  }
  //! upper_bound(s, x): the bucket's start, moved to it (either way, whatever the rounding of b / B).
  std::size_t upper(double x) const {
    const auto n_buckets = static_cast<double>(bucket.size());
    const double at = std::clamp(x * n_buckets, 0.0, n_buckets - 1);
    std::size_t i = bucket[static_cast<std::size_t>(at >= 0 ? at : 0.0)];  // NaN: bucket 0
    while (i > 0 && s[i - 1] > x) --i;
    while (i < s.size() && s[i] <= x) ++i;
    return i;
  }
  //! Point and derivative at parameter x in [0,1] (derivative of the segment holding x).
  void evaluate(double x, Vec3& point, Vec3& derivative) const {
    const std::size_t n = s.size();
    std::size_t i = upper(x);
    i = std::clamp<std::size_t>(i, 1, n - 1);
    // Skip zero-length segments so the derivative stays finite.
    while (i + 1 < n && s[i] <= s[i - 1]) ++i;
    const double len = s[i] - s[i - 1];
    if (len <= 0) {
      point = p[i];
      derivative.setZero();
      return;
    }
    const double a = std::clamp((x - s[i - 1]) / len, 0.0, 1.0);
    point = (1 - a) * p[i - 1] + a * p[i];
    derivative = (p[i] - p[i - 1]) / len;
  }
};

//! Bilinearly blended Coons patch of the four sides: bottom(u) = side 0, right(v) = side 1,
//! top(u) = side 2 at 1 - u, left(v) = side 3 at 1 - v.
struct CoonsPatch {
  std::array<Polyline, 4> side;
  Vec3 c00, c10, c11, c01;

  void evaluate(double u, double v, Vec3& s, Vec3& su, Vec3& sv) const {
    Vec3 b, db, r, dr, t, dt, l, dl;
    side[0].evaluate(u, b, db);
    side[1].evaluate(v, r, dr);
    side[2].evaluate(1 - u, t, dt);
    dt = -dt;
    side[3].evaluate(1 - v, l, dl);
    dl = -dl;
    s = (1 - v) * b + v * t + (1 - u) * l + u * r -
        ((1 - u) * (1 - v) * c00 + u * (1 - v) * c10 + (1 - u) * v * c01 + u * v * c11);
    su = (1 - v) * db + v * dt - l + r - (-(1 - v) * c00 + (1 - v) * c10 - v * c01 + v * c11);
    sv = -b + t + (1 - u) * dl + u * dr - (-(1 - u) * c00 - u * c10 + (1 - u) * c01 + u * c11);
  }
};

void parametrize_coons(const SurfaceMesh& mesh, const FitInput& input, std::size_t p, const PatchDisk& disk,
                       std::vector<Vec2>& uv, const ParametrizeOptions& options) {
  CoonsPatch coons;
  for (int k = 0; k < 4; ++k) {
    const PatchSide& ps = input.patch_sides[p][static_cast<std::size_t>(k)];
    const std::vector<Vertex>& chain = input.curve_vertices[ps.curve.index()];
    const std::vector<double> t = arc_length_parameters(mesh, chain);
    Polyline& line = coons.side[static_cast<std::size_t>(k)];
    const std::size_t m = chain.size();
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t c = ps.forward ? i : m - 1 - i;
      line.s.push_back(ps.forward ? t[c] : 1.0 - t[c]);
      line.p.push_back(mesh.position(chain[c]));
    }
    line.index();
  }
  coons.c00 = mesh.position(disk.vertices[disk.corners[0]]);
  coons.c10 = mesh.position(disk.vertices[disk.corners[1]]);
  coons.c11 = mesh.position(disk.vertices[disk.corners[2]]);
  coons.c01 = mesh.position(disk.vertices[disk.corners[3]]);

  const int g = std::max(options.coons_grid, 1);
  std::vector<Vec3> samples(static_cast<std::size_t>((g + 1) * (g + 1)));
  for (int a = 0; a <= g; ++a)
    for (int b = 0; b <= g; ++b) {
      Vec3 su, sv;
      coons.evaluate(static_cast<double>(a) / g, static_cast<double>(b) / g, samples[static_cast<std::size_t>(a * (g + 1) + b)], su, sv);
    }
  // The samples by coordinate, so that the distances to all of them are one vectorized loop.
  const std::size_t n_samples = samples.size();
  std::vector<double> sample_x(n_samples), sample_y(n_samples), sample_z(n_samples);
  for (std::size_t k = 0; k < n_samples; ++k) sample_x[k] = samples[k].x(), sample_y[k] = samples[k].y(), sample_z[k] = samples[k].z();
  const std::size_t first = disk.n_boundary;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(first, disk.vertices.size()), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<double> distance(n_samples);
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const Vec3& q = mesh.position(disk.vertices[i]);
      // Start: the nearest sample (the first of equals).
      {
        const double qx = q.x(), qy = q.y(), qz = q.z();
        for (std::size_t k = 0; k < n_samples; ++k) {
          const double dx = sample_x[k] - qx, dy = sample_y[k] - qy, dz = sample_z[k] - qz;
          distance[k] = dx * dx + dy * dy + dz * dz;
        }
      }
      std::size_t best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < n_samples; ++k)
        if (distance[k] < best_d) best_d = distance[k], best = k;
      double u = static_cast<double>(best / static_cast<std::size_t>(g + 1)) / g;
      double v = static_cast<double>(best % static_cast<std::size_t>(g + 1)) / g;
      // Gauss-Newton on |C(u,v) - q|^2, clamped to the square, step halved until the distance drops.
      Vec3 s, su, sv;
      coons.evaluate(u, v, s, su, sv);
      double d = (s - q).squaredNorm();
      for (int it = 0; it < options.coons_iterations; ++it) {
        const Vec3 r = q - s;
        Eigen::Matrix2d jtj;
        jtj << su.dot(su), su.dot(sv), su.dot(sv), sv.dot(sv);
        const Vec2 jtr(su.dot(r), sv.dot(r));
        Vec2 step = jtj.ldlt().solve(jtr);
        if (!step.allFinite()) break;
        bool accepted = false;
        bool converged = false;
        for (int h = 0; h < 30 && !accepted; ++h, step *= 0.5) {
          const double un = std::clamp(u + step.x(), 0.0, 1.0), vn = std::clamp(v + step.y(), 0.0, 1.0);
          // A move this small would end the iteration when accepted: stop without trying it (at the
          // minimum no step decreases the distance, and trying all 30 halvings there costs more
          // than the whole search before it).
          if (std::abs(un - u) + std::abs(vn - v) < 1e-13) {
            converged = true;
            break;
          }
          Vec3 sn, sun, svn;
          coons.evaluate(un, vn, sn, sun, svn);
          const double dn = (sn - q).squaredNorm();
          if (dn < d) {
            accepted = true;
            const double moved = std::abs(un - u) + std::abs(vn - v);
            u = un, v = vn, s = sn, su = sun, sv = svn, d = dn;
            if (moved < 1e-13) it = options.coons_iterations;
          }
        }
        if (!accepted || converged) break;
      }
      uv[i] = Vec2(u, v);
    }
  });
}

//! The interior vertices' parameters in uv (the boundary's given); returns count_flipped_faces of
//! the result.
std::size_t parametrize_mean_value(const SurfaceMesh& mesh, const PatchDisk& disk, std::vector<Vec2>& uv) {
  const std::size_t nb = disk.n_boundary;
  const std::size_t m = disk.vertices.size() - nb;
  if (m == 0) return count_flipped_faces(mesh, disk, uv);
  const detail::VertexIndex index(mesh.n_vertices(), disk.vertices);
  // The right-hand side and the solution with their two columns side by side, as the solver keeps them.
  MultilevelSolver::Block rhs = MultilevelSolver::Block::Zero(static_cast<Eigen::Index>(m), 2);
  // Row of interior vertex i: sum_j w_ij (x_i - x_j) = 0, w_ij = (tan(a/2) + tan(b/2)) / |x_i - x_j|,
  // a, b the angles at i next to edge ij; each face adds its angle's half-tangent to both edges at i.
  // Each row is gathered from the vertex's fan (an interior vertex's faces are all the patch's, and
  // each neighbour is one outgoing halfedge). The valences and the rows' sizes (the diagonal and the
  // interior neighbours; the boundary ones go to the right-hand side) are counted in parallel
  // first, then the rows are built in parallel straight into their places (fill_rows_in_place).
  MultilevelSolver::Matrix a(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  std::vector<int> valences(m), sizes(m);
  const auto n_boundary = static_cast<std::int32_t>(nb);
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m, 4096), [&](const tbb::blocked_range<std::size_t>& rows) {
      for (std::size_t row = rows.begin(); row != rows.end(); ++row) {
        int valence = 0, interior = 0;
        mesh.for_each_outgoing(disk.vertices[nb + row], [&](Halfedge h) {
          ++valence;
          interior += index[mesh.to_vertex(h)] >= n_boundary;
        });
        valences[row] = valence;
        sizes[row] = interior + 1;
      }
    });
  });
  // A chunk's row builder, with its scratch (sized to the largest fan met): the fan of vertex i by
  // outgoing halfedge, in the rotation's order (neighbour t, the edge to it, its length and the
  // weight gathered for it). Face t is (i, neighbour t, neighbour t + 1): the rotation
  // (SurfaceMesh::ccw_rotated, the opposite of the face's previous halfedge) goes from a face's
  // edge at i to the face's other one, and an interior vertex's fan is closed. The row is written
  // straight into its slot, insertion-sorted by column. `index` is this thread's (the fill is
  // isolated).
  struct Fan {
    std::vector<std::size_t> neighbour;
    std::vector<Vec3> edge;
    std::vector<double> length, inv_length, half_tan, weight;
    void reserve(std::size_t valence) {
      if (neighbour.size() >= valence) return;
      neighbour.resize(valence), edge.resize(valence);
      length.resize(valence), inv_length.resize(valence), half_tan.resize(valence), weight.resize(valence);
    }
  };
  auto make_fill = [&] {
    return [&, fan = Fan()](std::size_t row, int* inner, double* values) mutable {
      const std::size_t i = nb + row;
      const Vertex vi = disk.vertices[i];
      const Vec3 xi = mesh.position(vi);
      const auto valence = static_cast<std::size_t>(valences[row]);
      fan.reserve(valence);
      std::size_t* neighbour = fan.neighbour.data();
      Vec3* edge = fan.edge.data();
      double* length = fan.length.data();
      double* inv_length = fan.inv_length.data();
      double* half_tan = fan.half_tan.data();
      double* weight = fan.weight.data();
      {
        std::size_t t = 0;
        mesh.for_each_outgoing(vi, [&](Halfedge h) {
          const Vertex w = mesh.to_vertex(h);
          neighbour[t] = static_cast<std::size_t>(index[w]);
          edge[t] = mesh.position(w) - xi;
          ++t;
        });
      }
      // Independent passes (square roots and divisions overlap): edge lengths, each face's
      // half-tangent, then the weights.
      for (std::size_t t = 0; t < valence; ++t) {
        length[t] = edge[t].norm();
        inv_length[t] = 1.0 / std::max(length[t], std::numeric_limits<double>::min());
      }
      for (std::size_t t = 0; t < valence; ++t) {
        const std::size_t u = t + 1 == valence ? 0 : t + 1;  // face t's other edge at i
        const double denom = length[t] * length[u] + edge[t].dot(edge[u]);
        half_tan[t] = denom > 0 ? edge[t].cross(edge[u]).norm() / denom : 1e12;
      }
      // Edge t's weight: the half-tangents of its two faces (t and the one before) over its length.
      for (std::size_t t = 0; t < valence; ++t) {
        const std::size_t before = t == 0 ? valence - 1 : t - 1;
        weight[t] = half_tan[t] * inv_length[t] + half_tan[before] * inv_length[t];
      }
      double diagonal = 0;
      for (std::size_t t = 0; t < valence; ++t) diagonal += weight[t];
      // The diagonal, then each interior neighbour, inserted in column order (no column repeats);
      // boundary neighbours go to the right-hand side.
      inner[0] = static_cast<int>(row), values[0] = diagonal;
      int count = 1;
      for (std::size_t t = 0; t < valence; ++t) {
        const std::size_t other = neighbour[t];
        if (other < nb) {
          rhs.row(static_cast<Eigen::Index>(row)) += weight[t] * uv[other].transpose();
          continue;
        }
        const auto col = static_cast<int>(other - nb);
        int q = count++;
        for (; q > 0 && inner[q - 1] > col; --q) inner[q] = inner[q - 1], values[q] = values[q - 1];
        inner[q] = col, values[q] = -weight[t];
      }
      return count;
    };
  };
  detail::fill_rows_in_place(a, sizes, make_fill);
  // Stores x (clamped to the square) and counts the folds.
  auto store = [&](const MultilevelSolver::Block& x) {
    for (std::size_t i = 0; i < m; ++i)
      uv[nb + i] = Vec2(std::clamp(x(static_cast<Eigen::Index>(i), 0), 0.0, 1.0), std::clamp(x(static_cast<Eigen::Index>(i), 1), 0.0, 1.0));
    return count_flipped_faces(mesh, disk, uv, index);
  };
  // Unread by the nested start (the solve writes each column it finishes).
  MultilevelSolver::Block x(static_cast<Eigen::Index>(m), 2);
  if (rhs.norm() == 0) return store(MultilevelSolver::Block::Zero(static_cast<Eigen::Index>(m), 2));
  // Multigrid-preconditioned BiCGSTAB (linear in the patch size) from the nested-iteration guess to
  // a relative residual of 1e-5: initial parameters, which parameter correction refines only
  // slowly, so that rough errors of the map show in accurate fits even after many corrections. The
  // nested start leaves its error smooth (on a flat 120 x 120 grid up to 9e-5 of the square, where a
  // zero start to 1e-6 leaves 6e-7), and a smooth error is only another smooth parametrization: the
  // fits are those of the exact map. On the 6-quad sphere
  // (FitPatches.sphere_error_converges_at_about_fourth_order, 14 x 14 control points, 40
  // corrections) the RMS is 9.88e-7 from this map and 9.91e-7 from the exact one; from the nested
  // start to 1e-4 it is 1.01e-6 and to 1e-3 4.90e-6. On a noisy 141 x 141 grid patch it takes 3
  // iterations where a zero start to 1e-6 takes 5, for the same RMS after 5 corrections. On to
  // 1e-12 from there if that leaves a face flipped (the tolerance, not the map, would be at fault).
  const MultilevelSolver solver{std::move(a)};
  if (solver.solve(rhs, x, 1e-5, MultilevelSolver::Start::nested)) {
    if (const std::size_t flipped = store(x); flipped == 0) return flipped;
    if (solver.solve(rhs, x, 1e-12)) return store(x);
  }
  // Fallback when the iteration does not converge: a direct sparse LU.
  try {
    SparseLu lu;
    lu.compute(SparseLu::Matrix(solver.matrix()));
    x = lu.solve(Eigen::MatrixX2d(rhs));
  } catch (const SolverError& e) {
    throw SolverError(std::string("mean-value parametrization: ") + e.what());
  }
  return store(x);
}

}  // namespace

PatchParametrization parametrize_patch(const SurfaceMesh& mesh, const FitInput& input, std::size_t p,
                                       const ParametrizeOptions& options) {
  return parametrize_patch(mesh, input, p, patch_disk(mesh, input, p), options);
}

PatchParametrization parametrize_patch(const SurfaceMesh& mesh, const FitInput& input, std::size_t p, PatchDisk disk,
                                       const ParametrizeOptions& options) {
  PatchParametrization result;
  result.disk = std::move(disk);
  const PatchDisk& d = result.disk;
  result.uv.assign(d.vertices.size(), Vec2::Zero());
  // Boundary: each side by its curve's arc length in the curve's own direction.
  std::size_t at = 0;
  for (int k = 0; k < 4; ++k) {
    const PatchSide& ps = input.patch_sides[p][static_cast<std::size_t>(k)];
    const std::vector<double> t = arc_length_parameters(mesh, input.curve_vertices[ps.curve.index()]);
    const std::size_t m = t.size();
    for (std::size_t i = 0; i + 1 < m && at < d.n_boundary; ++i, ++at) {
      const double s = ps.forward ? t[i] : 1.0 - t[m - 1 - i];
      result.uv[at] = side_to_square(k, s);
    }
  }
  if (options.method != Parametrization::harmonic) {
    std::vector<Vec2> uv = result.uv;
    parametrize_coons(mesh, input, p, d, uv, options);
    result.coons_flipped_faces = count_flipped_faces(mesh, d, uv);
    if (options.method == Parametrization::coons || result.coons_flipped_faces == 0) {
      result.uv = std::move(uv);
      result.method = Parametrization::coons;
      result.flipped_faces = result.coons_flipped_faces;
      return result;
    }
  }
  result.flipped_faces = parametrize_mean_value(mesh, d, result.uv);
  result.method = Parametrization::harmonic;
  return result;
}

}  // namespace meshfit
