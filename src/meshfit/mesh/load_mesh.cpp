#include "meshfit/mesh/load_mesh.h"

#include <chrono>
#include <ctime>

#include "meshfit/core/error.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double cpu_seconds_since(std::clock_t c0) { return static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC; }
}  // namespace

LoadedMesh load_mesh(const std::string& input, const LoadOptions& options) {
  LoadedMesh r;
  r.source = input;
  auto t0 = std::chrono::steady_clock::now();
  std::clock_t c0 = std::clock();
  constexpr std::string_view shape_prefix = "shape:";
  PolygonSoup soup = input.starts_with(shape_prefix) ? shapes::by_name(input.substr(shape_prefix.size()))
                                                      : read_mesh(input, options.read);
  r.read_seconds = seconds_since(t0);
  r.read_cpu_seconds = cpu_seconds_since(c0);
  r.format = soup.format;
  r.soup_vertices = soup.n_vertices();
  r.soup_faces = soup.n_faces();
  t0 = std::chrono::steady_clock::now();
  c0 = std::clock();
  r.build = build_mesh(std::move(soup), options.build);  // the positions move into the mesh
  r.build_seconds = seconds_since(t0);
  r.build_cpu_seconds = cpu_seconds_since(c0);
  return r;
}

LoadedMesh load_mesh_or_throw(const std::string& input, const LoadOptions& options) {
  LoadedMesh r = load_mesh(input, options);
  throw_if_unusable(r.build);
  return r;
}

}  // namespace meshfit
