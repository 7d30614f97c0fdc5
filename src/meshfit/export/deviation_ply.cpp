#include "meshfit/export/deviation_ply.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "meshfit/core/error.h"
#include "meshfit/mesh/polygon_soup.h"
#include "meshfit/mesh/write_mesh.h"

namespace meshfit {

std::array<std::uint8_t, 3> deviation_color(double distance, double scale) {
  const double t = distance / scale;
  if (!(t <= 1.0)) return {255, 0, 255};
  static const double stops[5][3] = {{0, 0, 255}, {0, 255, 255}, {0, 255, 0}, {255, 255, 0}, {255, 0, 0}};
  const double x = std::max(t, 0.0) * 4.0;
  const int i = std::min(static_cast<int>(x), 3);
  const double w = x - i;
  std::array<std::uint8_t, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround((1 - w) * stops[i][k] + w * stops[i + 1][k]));
  return c;
}

void write_deviation_ply(const std::filesystem::path& path, const SurfaceMesh& mesh, const std::vector<double>& distances,
                         double scale) {
  if (!(scale > 0) || !std::isfinite(scale)) {
    std::ostringstream m;
    m << path.string() << ": deviation colour scale must be positive and finite, not " << scale;
    throw InvalidInputError(m.str());
  }
  if (distances.size() != mesh.n_vertices()) {
    std::ostringstream m;
    m << path.string() << ": " << distances.size() << " distances for " << mesh.n_vertices() << " vertices";
    throw InvalidInputError(m.str());
  }
  MeshAttributes attributes;
  attributes.vertex_colors.reserve(distances.size());
  for (std::size_t v = 0; v < distances.size(); ++v) {
    if (!(distances[v] >= 0) || !std::isfinite(distances[v])) {
      std::ostringstream m;
      m << path.string() << ": vertex " << v << " has distance " << distances[v];
      throw InvalidInputError(m.str());
    }
    attributes.vertex_colors.push_back(deviation_color(distances[v], scale));
  }
  attributes.vertex_doubles.emplace_back("deviation", distances);
  write_mesh(path, to_soup(mesh, "deviation"), {.format = MeshFormat::ply_binary_le}, attributes);
}

}  // namespace meshfit
