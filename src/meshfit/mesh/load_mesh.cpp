#include "meshfit/mesh/load_mesh.h"

#include <chrono>

#include "meshfit/core/error.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

LoadedMesh load_mesh(const std::string& input, const LoadOptions& options) {
  LoadedMesh r;
  r.source = input;
  auto t0 = std::chrono::steady_clock::now();
  constexpr std::string_view shape_prefix = "shape:";
  PolygonSoup soup = input.starts_with(shape_prefix) ? shapes::by_name(input.substr(shape_prefix.size()))
                                                      : read_mesh(input, options.read);
  r.read_seconds = seconds_since(t0);
  r.format = soup.format;
  r.soup_vertices = soup.n_vertices();
  r.soup_faces = soup.n_faces();
  t0 = std::chrono::steady_clock::now();
  r.build = build_mesh(std::move(soup), options.build);  // the positions move into the mesh
  r.build_seconds = seconds_since(t0);
  return r;
}

LoadedMesh load_mesh_or_throw(const std::string& input, const LoadOptions& options) {
  LoadedMesh r = load_mesh(input, options);
  throw_if_unusable(r.build);
  return r;
}

}  // namespace meshfit
