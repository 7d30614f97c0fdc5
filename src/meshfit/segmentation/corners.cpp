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

//! Uniform grid over face bounding boxes, in CSR form.
class FaceGrid {
 public:
  explicit FaceGrid(const SurfaceMesh& mesh) : mesh_(mesh) {
    lo_ = hi_ = mesh.position(Vertex(0));
    double edge_sum = 0;
    for (const Vec3& p : mesh.positions()) {
      lo_ = lo_.cwiseMin(p);
      hi_ = hi_.cwiseMax(p);
    }
    for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
      const auto v = mesh.vertices(Face(f));
      edge_sum += (mesh.position(v[0]) - mesh.position(v[1])).norm();
    }
    const double nf = static_cast<double>(mesh.n_faces());
    const Vec3 ext = hi_ - lo_;
    // Cells about one edge long, but no more than about two cells per face in all.
    h_ = std::max(edge_sum / nf, std::cbrt(ext.x() * ext.y() * ext.z() / (2 * nf)));
    if (!(h_ > 0)) h_ = std::max(ext.maxCoeff(), 1.0);
    for (int a = 0; a < 3; ++a) n_[a] = std::clamp(static_cast<long>(std::floor(ext[a] / h_)) + 1, 1L, 1L << 20);
    while (static_cast<double>(n_[0]) * static_cast<double>(n_[1]) * static_cast<double>(n_[2]) > 4 * nf + 64) {
      h_ *= 1.25;
      for (int a = 0; a < 3; ++a) n_[a] = std::clamp(static_cast<long>(std::floor(ext[a] / h_)) + 1, 1L, 1L << 20);
    }
    const auto n_cells = static_cast<std::size_t>(n_[0] * n_[1] * n_[2]);
    offsets_.assign(n_cells + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::uint32_t> fill;
      if (pass == 1) {
        for (std::size_t c = 0; c < n_cells; ++c) offsets_[c + 1] += offsets_[c];
        faces_.resize(offsets_.back());
        fill.assign(offsets_.begin(), offsets_.end() - 1);
      }
      for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
        const auto v = mesh.vertices(Face(f));
        Vec3 flo = mesh.position(v[0]), fhi = flo;
        for (int i = 1; i < 3; ++i) {
          flo = flo.cwiseMin(mesh.position(v[i]));
          fhi = fhi.cwiseMax(mesh.position(v[i]));
        }
        const auto a = cell(flo), b = cell(fhi);
        for (long x = a[0]; x <= b[0]; ++x)
          for (long y = a[1]; y <= b[1]; ++y)
            for (long z = a[2]; z <= b[2]; ++z) {
              const std::size_t c = index(x, y, z);
              if (pass == 0) ++offsets_[c + 1];
              else faces_[fill[c]++] = static_cast<std::int32_t>(f);
            }
      }
    }
  }

  //! Closest face to p; stops early (returning no face) once nothing within `limit` can remain.
  SnappedCorner closest(const Vec3& p, double limit) const {
    SnappedCorner best{Face(), Vec3::Zero(), std::numeric_limits<double>::infinity()};
    const auto c0 = cell(p);
    for (long r = 0;; ++r) {
      const std::array<long, 3> lo{c0[0] - r, c0[1] - r, c0[2] - r}, hi{c0[0] + r, c0[1] + r, c0[2] + r};
      for (long x = std::max(lo[0], 0L); x <= std::min(hi[0], n_[0] - 1); ++x)
        for (long y = std::max(lo[1], 0L); y <= std::min(hi[1], n_[1] - 1); ++y) {
          const bool shell_xy = x == lo[0] || x == hi[0] || y == lo[1] || y == hi[1];
          for (long z = std::max(lo[2], 0L); z <= std::min(hi[2], n_[2] - 1); ++z) {
            if (!shell_xy && z != lo[2] && z != hi[2]) {
              z = hi[2] - 1;  // skip the inside, already searched
              continue;
            }
            const std::size_t c = index(x, y, z);
            for (std::uint32_t k = offsets_[c]; k < offsets_[c + 1]; ++k) test(p, faces_[k], best);
          }
        }
      // Anything not yet searched lies in cells outside the box of rings 0..r.
      double bound = std::numeric_limits<double>::infinity();
      bool all = true;
      for (int a = 0; a < 3; ++a) {
        if (lo[a] > 0) {
          all = false;
          bound = std::min(bound, std::max(0.0, p[a] - (lo_[a] + static_cast<double>(lo[a]) * h_)));
        }
        if (hi[a] < n_[a] - 1) {
          all = false;
          bound = std::min(bound, std::max(0.0, (lo_[a] + static_cast<double>(hi[a] + 1) * h_) - p[a]));
        }
      }
      if (all || best.distance <= bound) return best;
      if (bound > limit) return best.distance <= limit ? best : SnappedCorner{Face(), Vec3::Zero(), best.distance};
    }
  }

  //! Brute force, for the error message of a point far from the mesh.
  SnappedCorner brute_force(const Vec3& p) const {
    SnappedCorner best{Face(), Vec3::Zero(), std::numeric_limits<double>::infinity()};
    for (std::size_t f = 0; f < mesh_.n_faces(); ++f) test(p, static_cast<std::int32_t>(f), best);
    return best;
  }

 private:
  void test(const Vec3& p, std::int32_t f, SnappedCorner& best) const {
    const auto v = mesh_.vertices(Face(f));
    const Vec3 q = closest_point_on_triangle(p, mesh_.position(v[0]), mesh_.position(v[1]), mesh_.position(v[2]));
    const double d = (q - p).norm();
    if (d < best.distance || (d == best.distance && f < best.face.value())) best = {Face(f), q, d};
  }
  std::array<long, 3> cell(const Vec3& p) const {
    std::array<long, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const double x = std::floor((p[a] - lo_[a]) / h_);
      c[static_cast<std::size_t>(a)] = std::clamp(std::isfinite(x) ? static_cast<long>(std::clamp(x, -1.0, 1e9)) : 0L, 0L, n_[a] - 1);
    }
    return c;
  }
  std::size_t index(long x, long y, long z) const { return static_cast<std::size_t>((x * n_[1] + y) * n_[2] + z); }

  const SurfaceMesh& mesh_;
  Vec3 lo_, hi_;
  double h_ = 1;
  std::array<long, 3> n_{1, 1, 1};
  std::vector<std::uint32_t> offsets_;
  std::vector<std::int32_t> faces_;
};

}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the vertices, edges and face (Ericson, Real-Time Collision Detection §5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(denom > 0)) return a;  // degenerate triangle
  return a + ab * (vb / denom) + ac * (vc / denom);
}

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
