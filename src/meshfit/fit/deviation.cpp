#include "meshfit/fit/deviation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>

#include <tbb/parallel_for.h>

#include "meshfit/mesh/closest_face.h"

#include "meshfit/core/error.h"

namespace meshfit {

std::vector<std::vector<std::size_t>> vertex_patches(const SurfaceMesh& mesh, const FitInput& input) {
  std::vector<std::vector<std::size_t>> result(mesh.n_vertices());
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const std::size_t p = input.face_patch[f].index();
    for (const Vertex v : mesh.vertices(Face(static_cast<std::int32_t>(f)))) {
      auto& list = result[v.index()];
      if (std::find(list.begin(), list.end(), p) == list.end()) list.push_back(p);
    }
  }
  for (auto& list : result) std::sort(list.begin(), list.end());
  return result;
}

std::vector<VertexClosestPoint> vertex_closest_points(const SurfaceMesh& mesh, const FitInput& input, const PatchNetwork& network,
                                                      const ClosestPointOptions& options, const std::function<void(double)>& progress) {
  if (input.face_patch.size() != mesh.n_faces() || network.patches.size() != input.n_patches()) {
    std::ostringstream m;
    m << "deviation: " << network.patches.size() << " surfaces for " << input.n_patches() << " patches, "
      << input.face_patch.size() << " face patches for " << mesh.n_faces() << " faces";
    throw InvalidInputError(m.str());
  }
  for (std::size_t f = 0; f < input.face_patch.size(); ++f)
    if (!input.face_patch[f].valid() || input.face_patch[f].index() >= input.n_patches()) {
      std::ostringstream m;
      m << "deviation: face " << f << " has no patch";
      throw InvalidInputError(m.str());
    }
  std::vector<std::size_t> all(mesh.n_vertices());
  std::iota(all.begin(), all.end(), std::size_t{0});
  return closest_points_of_vertices(mesh, vertex_patches(mesh, input), network, all, options, progress);
}

std::vector<VertexClosestPoint> closest_points_of_vertices(const SurfaceMesh& mesh, const std::vector<std::vector<std::size_t>>& patches_of,
                                                           const PatchNetwork& network, const std::vector<std::size_t>& vertices,
                                                           const ClosestPointOptions& options, const std::function<void(double)>& progress) {
  std::vector<char> needed(network.patches.size(), 0);
  for (const std::size_t v : vertices)
    for (const std::size_t p : patches_of[v]) needed[p] = 1;
  std::vector<std::optional<SurfaceProjector>> projectors(network.patches.size());
  tbb::parallel_for(std::size_t{0}, projectors.size(), [&](std::size_t p) {
    if (needed[p]) projectors[p].emplace(network.patches[p], options);
  });
  std::vector<VertexClosestPoint> result(vertices.size());
  std::atomic<std::size_t> done{0};
  const std::size_t n = vertices.size(), step = std::max<std::size_t>(1, n / 100);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const std::size_t v = vertices[i];
    VertexClosestPoint& best = result[i];
    best.closest.point = mesh.positions()[v];
    best.closest.distance = patches_of[v].empty() ? 0.0 : std::numeric_limits<double>::infinity();
    for (const std::size_t p : patches_of[v]) {
      const SurfaceClosestPoint c = projectors[p]->closest_point(mesh.positions()[v]);
      if (c.distance < best.closest.distance) best = {p, c};
    }
    if (progress)
      if (const std::size_t k = done.fetch_add(1, std::memory_order_relaxed) + 1; k % step == 0 || k == n)
        progress(static_cast<double>(k) / static_cast<double>(n));
  });
  return result;
}

std::vector<double> vertex_deviation(const SurfaceMesh& mesh, const FitInput& input, const PatchNetwork& network,
                                     const ClosestPointOptions& options, const std::function<void(double)>& progress) {
  const std::vector<VertexClosestPoint> closest = vertex_closest_points(mesh, input, network, options, progress);
  std::vector<double> distances(closest.size());
  for (std::size_t v = 0; v < closest.size(); ++v) distances[v] = closest[v].closest.distance;
  return distances;
}

namespace {

//! The parameters of a grid on [lo, hi] of `steps` per span between consecutive distinct knots.
std::vector<double> sample_parameters(const std::vector<double>& knots, double lo, double hi, int steps) {
  std::vector<double> breaks;
  for (const double k : knots)
    if (k >= lo && k <= hi && (breaks.empty() || k > breaks.back())) breaks.push_back(k);
  std::vector<double> t;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i)
    for (int s = 0; s < steps; ++s) t.push_back(breaks[i] + (breaks[i + 1] - breaks[i]) * s / steps);
  t.push_back(hi);
  return t;
}

}  // namespace

SurfaceToMesh surface_to_mesh(const SurfaceMesh& mesh, const PatchNetwork& network, int samples_per_span) {
  const FaceGrid grid(mesh);
  struct PatchSamples {
    double max = 0, sum2 = 0;
    std::size_t count = 0;
    Vec3 worst = Vec3::Zero();
  };
  std::vector<PatchSamples> per_patch(network.patches.size());
  tbb::parallel_for(std::size_t{0}, network.patches.size(), [&](std::size_t p) {
    const BSplineSurface& s = network.patches[p];
    const std::vector<double> us = sample_parameters(s.knots_u(), s.u_min(), s.u_max(), samples_per_span);
    const std::vector<double> vs = sample_parameters(s.knots_v(), s.v_min(), s.v_max(), samples_per_span);
    PatchSamples& r = per_patch[p];
    for (const double u : us)
      for (const double v : vs) {
        const Vec3 x = s.evaluate(u, v);
        const double d = grid.closest(x).distance;
        r.sum2 += d * d;
        ++r.count;
        if (d > r.max || r.count == 1) r.max = d, r.worst = x;
      }
  });
  SurfaceToMesh out;
  double sum2 = 0;
  out.patch_max.reserve(per_patch.size());
  for (std::size_t p = 0; p < per_patch.size(); ++p) {
    const PatchSamples& r = per_patch[p];
    out.patch_max.push_back(r.max);
    sum2 += r.sum2;
    out.samples += r.count;
    if (r.max > out.max) out.max = r.max, out.worst_patch = p, out.worst_point = r.worst;
  }
  out.rms = out.samples ? std::sqrt(sum2 / static_cast<double>(out.samples)) : 0.0;
  return out;
}

}  // namespace meshfit
