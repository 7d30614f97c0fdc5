#include "meshfit/segmentation/corners.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "meshfit/core/error.h"
#include "meshfit/core/json_file.h"

namespace meshfit {

Vertex nearest_vertex_of_face(const SurfaceMesh& mesh, Face f, const Vec3& p) {
  Vertex best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const Vertex v : mesh.vertices(f))
    if (const double d = (mesh.position(v) - p).squaredNorm(); d < best_d) best_d = d, best = v;
  return best;
}

std::string point_text(const Vec3& p) {
  std::ostringstream s;
  s.precision(10);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

namespace {

std::vector<CornerPoint> parse_json(std::string_view text, const std::string& source) {
  const nlohmann::json j = parse_json_text(text, source);
  const nlohmann::json* list = &j;
  if (j.is_object()) {
    if (!j.contains("corners")) throw InvalidInputError(source + ": the JSON object has no \"corners\" array");
    list = &j["corners"];
  }
  if (!list->is_array()) throw InvalidInputError(source + ": \"corners\" is not an array");
  std::vector<CornerPoint> points;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const auto& c = (*list)[i];
    const std::string where = source + " corner " + std::to_string(i);
    if (!c.is_array() || c.size() != 3 || !std::all_of(c.begin(), c.end(), [](const auto& x) { return x.is_number(); }))
      throw InvalidInputError(where + ": expected [x, y, z] with three numbers, got " + c.dump());
    const Vec3 p(c[0].get<double>(), c[1].get<double>(), c[2].get<double>());
    if (!p.allFinite()) throw InvalidInputError(where + ": coordinates are not finite");
    points.push_back({p, where});
  }
  return points;
}

std::vector<CornerPoint> parse_lines(std::string_view text, const std::string& source) {
  std::vector<CornerPoint> points;
  std::size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string line(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream in(line);
    in.imbue(std::locale::classic());
    std::string first;
    if (!(in >> first)) continue;  // blank or comment
    const std::string where = source + " line " + std::to_string(line_no);
    std::istringstream all(line);
    all.imbue(std::locale::classic());
    double x = 0, y = 0, z = 0;
    std::string extra;
    if (!(all >> x >> y >> z) || (all >> extra))
      throw InvalidInputError(where + ": expected three numbers \"x y z\", got \"" + line + "\"");
    const Vec3 p(x, y, z);
    if (!p.allFinite()) throw InvalidInputError(where + ": coordinates are not finite");
    points.push_back({p, where});
  }
  return points;
}

}  // namespace

std::vector<CornerPoint> parse_corner_points(std::string_view text, const std::string& source) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && (text[first] == '{' || text[first] == '[')) return parse_json(text, source);
  return parse_lines(text, source);
}

std::vector<CornerPoint> read_corner_points(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path.string() + ": no such corner file");
  if (std::filesystem::is_directory(path, ec)) throw IoError(path.string() + ": is a directory, not a corner file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open the corner file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read failed");
  return parse_corner_points(s.str(), path.string());
}

double snap_tolerance(const SurfaceMesh& mesh, const SnapOptions& options) {
  if (options.tolerance) return *options.tolerance;
  if (mesh.empty()) return 0;
  return options.relative_tolerance * mesh.bounding_box().diagonal();
}

std::vector<SnappedCorner> snap_corners(const SurfaceMesh& mesh, const std::vector<CornerPoint>& points, const SnapOptions& options) {
  if (points.empty()) return {};
  if (mesh.empty()) throw InvalidInputError("cannot snap corner points to an empty mesh");
  const double tolerance = snap_tolerance(mesh, options);
  const FaceGrid grid(mesh);
  std::vector<SnappedCorner> result;
  result.reserve(points.size());
  for (const auto& cp : points) {
    SnappedCorner s = grid.closest(cp.position, tolerance);
    if (!s.face.valid() || s.distance > tolerance) {
      const SnappedCorner exact = grid.brute_force(cp.position);
      std::ostringstream msg;
      msg << cp.where << ": corner point " << point_text(cp.position);
      if (exact.face.valid() && std::isfinite(exact.distance)) {
        msg << " is " << exact.distance << " from the mesh (nearest face " << exact.face.value() << ")";
      } else {
        // So far out that squared distances overflow: the distance to the bounding box, which
        // stableNorm measures without squaring.
        const SurfaceMesh::Box box = mesh.bounding_box();
        const Vec3 outside = cp.position - cp.position.cwiseMax(box.lo).cwiseMin(box.hi);
        msg << " is at least " << outside.stableNorm() << " from the mesh (outside its bounding box)";
      }
      msg << ", farther than the tolerance " << tolerance;
      throw InvalidInputError(msg.str());
    }
    result.push_back(s);
  }
  return result;
}

}  // namespace meshfit
