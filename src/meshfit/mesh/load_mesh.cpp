#include "meshfit/mesh/load_mesh.h"

#include "meshfit/core/error.h"
#include "meshfit/core/stopwatch.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {

LoadedMesh load_mesh(const std::string& input, const LoadOptions& options) {
  LoadedMesh r;
  r.source = input;
  Stopwatch t;
  constexpr std::string_view shape_prefix = "shape:";
  PolygonSoup soup = input.starts_with(shape_prefix) ? shapes::by_name(input.substr(shape_prefix.size()))
                                                      : read_mesh(input, options.read);
  r.read_seconds = t.wall_seconds();
  r.read_cpu_seconds = t.cpu_seconds();
  r.format = soup.format;
  r.soup_vertices = soup.n_vertices();
  r.soup_faces = soup.n_faces();
  t = {};
  r.build = build_mesh(std::move(soup), options.build);  // the positions move into the mesh
  r.build_seconds = t.wall_seconds();
  r.build_cpu_seconds = t.cpu_seconds();
  return r;
}

LoadedMesh load_mesh_or_throw(const std::string& input, const LoadOptions& options) {
  LoadedMesh r = load_mesh(input, options);
  throw_if_unusable(r.build);
  return r;
}

}  // namespace meshfit
