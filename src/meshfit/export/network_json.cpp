#include "meshfit/export/network_json.h"

#include <cmath>
#include <sstream>

#include "meshfit/core/atomic_file.h"
#include "meshfit/core/error.h"
#include "meshfit/core/json_file.h"
#include "meshfit/export/write_cad.h"
#include "meshfit/spline/knot_vector.h"

namespace meshfit {
namespace {

using json = nlohmann::json;

json point_json(const Vec3& x) { return json::array({x.x(), x.y(), x.z()}); }

//! Reading: every failure names the document and the entry.
class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InvalidInputError(source_ + ": " + (where.empty() ? "" : where + ": ") + what);
  }

  const json& get(const json& object, const char* key, const std::string& where) const {
    if (!object.is_object()) fail(where, "expected an object, found " + std::string(object.type_name()));
    const auto it = object.find(key);
    if (it == object.end()) fail(where, std::string("missing key \"") + key + "\"");
    return *it;
  }

  const json& array(const json& j, const std::string& where) const {
    if (!j.is_array()) fail(where, "expected an array, found " + std::string(j.type_name()));
    return j;
  }

  std::int64_t integer(const json& j, const std::string& where, std::int64_t lo, std::int64_t hi) const {
    if (!j.is_number_integer()) fail(where, "expected an integer, found " + std::string(j.type_name()));
    const bool too_big = j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(hi);
    const auto v = j.get<std::int64_t>();
    if (too_big || v < lo || v > hi)
      fail(where, j.dump() + " is out of range (" + std::to_string(lo) + " to " + std::to_string(hi) + ")");
    return v;
  }

  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "expected a number, found " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "not a finite number");
    return v;
  }

  Vec3 point(const json& j, const std::string& where) const {
    if (!j.is_array() || j.size() != 3) fail(where, "expected [x, y, z]");
    return Vec3(number(j[0], where + "[0]"), number(j[1], where + "[1]"), number(j[2], where + "[2]"));
  }

 private:
  std::string source_;
};

std::string at(const std::string& base, std::size_t i) { return base + "[" + std::to_string(i) + "]"; }

}  // namespace

json network_to_json(const PatchNetwork& network, const PatchSides& sides) {
  if (network.patches.empty()) throw InvalidInputError("network JSON: no patches");
  if (sides.size() != network.patches.size()) throw InvalidInputError("network JSON: patch side lists do not match the patches");
  const BSplineSurface& first = network.patches.front();
  const bool one_count = network.map.uniform_count() > 0;
  for (std::size_t p = 0; p < network.patches.size(); ++p) {
    const BSplineSurface& s = network.patches[p];
    if (s.degree_u() != first.degree_u() || s.degree_v() != first.degree_u())
      throw InvalidInputError("network JSON: patch " + std::to_string(p) + " has another degree than patch 0 (the format holds one, the same in u and v)");
    const bool knots_ok = one_count ? s.knots_u() == first.knots_u() && s.knots_v() == first.knots_u()
                                    : s.knots_u() == clamped_uniform_knots(first.degree_u(), s.n_u()) &&
                                          s.knots_v() == clamped_uniform_knots(first.degree_u(), s.n_v());
    if (!knots_ok)
      throw InvalidInputError("network JSON: patch " + std::to_string(p) + (one_count ? " has another knot vector than patch 0 (the format holds one, the same in u and v)"
                                                                                     : " is not on clamped uniform knots (the format holds their counts)"));
  }
  json curves = json::array();
  for (std::size_t c = 0; c < network.map.curve.size(); ++c) {
    const auto& cps = network.map.curve[c];
    if (cps.empty()) continue;
    json curve = {{"id", c}, {"start", cps.front()}, {"end", cps.back()}};
    if (!one_count) curve["control_points"] = cps.size();
    curves.push_back(std::move(curve));
  }
  json patches = json::array();
  for (std::size_t p = 0; p < network.patches.size(); ++p) {
    json side_list = json::array();
    for (const PatchSide& s : sides[p]) side_list.push_back(json::array({s.curve.value(), s.forward}));
    json cps = json::array();
    for (const Vec3& x : network.patches[p].control_points()) cps.push_back(point_json(x));
    patches.push_back({{"sides", std::move(side_list)}, {"control_points", std::move(cps)}});
  }
  json j;
  j["format"] = network_format;
  j["generator"] = generator_name();
  j["degree"] = first.degree_u();
  if (one_count) {
    j["control_points_per_side"] = first.n_u();
    j["knots"] = first.knots_u();
  }
  j["corners"] = network.map.n_corners;
  j["curves"] = std::move(curves);
  j["patches"] = std::move(patches);
  return j;
}

NetworkDocument network_from_json(const json& j, const std::string& source) {
  const Reader r(source);
  const json& format = r.get(j, "format", "");
  if (!format.is_string() || format.get<std::string>() != network_format)
    r.fail("format", "expected \"" + std::string(network_format) + "\", found " + format.dump());
  const json& patches = r.array(r.get(j, "patches", ""), "patches");
  if (patches.empty()) r.fail("patches", "no patches");
  const std::size_t n_patches = patches.size();
  const int degree = static_cast<int>(r.integer(r.get(j, "degree", ""), "degree", 1, max_spline_degree));
  // One count and knot vector for every side, or (without "control_points_per_side") a count per
  // curve on clamped uniform knots. A patch's control net is n_u * n_v points; counts are bounded
  // before anything is allocated from them.
  constexpr int max_count = 4096;
  const bool one_count = j.is_object() && j.contains("control_points_per_side");
  int n = 0;
  std::vector<double> knots;
  if (one_count) {
    n = static_cast<int>(r.integer(r.get(j, "control_points_per_side", ""), "control_points_per_side", degree + 1, max_count));
    const json& knots_json = r.array(r.get(j, "knots", ""), "knots");
    for (std::size_t i = 0; i < knots_json.size(); ++i) knots.push_back(r.number(knots_json[i], at("knots", i)));
    try {
      validate_knot_vector(knots, degree, n);
    } catch (const InvalidInputError& e) {
      r.fail("knots", e.what());
    }
    if (!is_clamped(knots, degree)) r.fail("knots", "the knot vector is not clamped");
  }
  const auto n_corners = static_cast<std::size_t>(r.integer(r.get(j, "corners", ""), "corners", 1, static_cast<std::int64_t>(4 * n_patches)));

  // Curves: ids increasing, bounded so that a huge id cannot make a huge table.
  const json& curves = r.array(r.get(j, "curves", ""), "curves");
  const auto max_id = static_cast<std::int64_t>(64 * curves.size() + 1024);
  NetworkDocument doc;
  ControlPointMap& map = doc.network.map;
  map.degree = degree;
  map.n_corners = n_corners;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const std::string where = at("curves", i);
    const auto id = static_cast<std::size_t>(r.integer(r.get(curves[i], "id", where), where + ".id", 0, max_id));
    if (id < map.curve.size()) r.fail(where + ".id", "curve ids must increase (" + std::to_string(id) + " after " + std::to_string(map.curve.size() - 1) + ")");
    map.curve.resize(id + 1);
    auto& cps = map.curve[id];
    const int count = one_count ? n : static_cast<int>(r.integer(r.get(curves[i], "control_points", where), where + ".control_points", degree + 1, max_count));
    cps.assign(static_cast<std::size_t>(count), -1);
    const auto corner_hi = static_cast<std::int64_t>(n_corners) - 1;
    cps.front() = static_cast<std::int32_t>(r.integer(r.get(curves[i], "start", where), where + ".start", 0, corner_hi));
    cps.back() = static_cast<std::int32_t>(r.integer(r.get(curves[i], "end", where), where + ".end", 0, corner_hi));
  }
  auto next = static_cast<std::int32_t>(n_corners);
  for (auto& cps : map.curve)
    for (std::size_t k = 1; !cps.empty() && k + 1 < cps.size(); ++k) cps[k] = next++;

  // Patches: sides, the map, control points.
  std::vector<int> uses(map.curve.size(), 0);
  doc.sides.resize(n_patches);
  map.patch.resize(n_patches);
  map.size.resize(n_patches);
  for (std::size_t p = 0; p < n_patches; ++p) {
    const std::string where = at("patches", p);
    const json& sides = r.array(r.get(patches[p], "sides", where), where + ".sides");
    if (sides.size() != 4) r.fail(where + ".sides", "expected 4 sides, found " + std::to_string(sides.size()));
    for (std::size_t k = 0; k < 4; ++k) {
      const std::string sw = at(where + ".sides", k);
      const json& s = sides[k];
      if (!s.is_array() || s.size() != 2 || !s[1].is_boolean()) r.fail(sw, "expected [curve id, forward]");
      const auto c = static_cast<std::size_t>(r.integer(s[0], sw, 0, max_id));
      if (c >= map.curve.size() || map.curve[c].empty()) r.fail(sw, "curve " + std::to_string(c) + " is not in \"curves\"");
      if (++uses[c] > 2) r.fail(sw, "curve " + std::to_string(c) + " is a side of more than two patches");
      doc.sides[p][k] = {CurveId(static_cast<std::int32_t>(c)), s[1].get<bool>()};
    }
    for (std::size_t k = 0; k < 4; ++k) {
      const PatchSide& s = doc.sides[p][k];
      const PatchSide& t = doc.sides[p][(k + 1) % 4];
      const auto& a = map.curve[s.curve.index()];
      const auto& b = map.curve[t.curve.index()];
      const std::int32_t end = s.forward ? a.back() : a.front(), start = t.forward ? b.front() : b.back();
      if (end != start)
        r.fail(at(where + ".sides", k), "ends at corner " + std::to_string(end) + " but side " + std::to_string((k + 1) % 4) +
                                            " starts at corner " + std::to_string(start));
    }
    const int n_u = static_cast<int>(map.curve[doc.sides[p][0].curve.index()].size());
    const int n_v = static_cast<int>(map.curve[doc.sides[p][1].curve.index()].size());
    for (std::size_t k = 2; k < 4; ++k)
      if (const auto m = map.curve[doc.sides[p][k].curve.index()].size(); static_cast<int>(m) != side_count(static_cast<int>(k), n_u, n_v))
        r.fail(at(where + ".sides", k), "curve " + std::to_string(doc.sides[p][k].curve.value()) + " has " + std::to_string(m) +
                                            " control points, the opposite side " + std::to_string(side_count(static_cast<int>(k), n_u, n_v)));
    map.size[p] = {n_u, n_v};
    // The control points' count before the map is allocated from the counts.
    const std::string cps_where = where + ".control_points";
    if (const json& cps = r.array(r.get(patches[p], "control_points", where), cps_where); cps.size() != static_cast<std::size_t>(n_u) * static_cast<std::size_t>(n_v))
      r.fail(cps_where, "expected " + std::to_string(static_cast<std::size_t>(n_u) * static_cast<std::size_t>(n_v)) + " control points (" +
                            std::to_string(n_u) + " by " + std::to_string(n_v) + "), found " + std::to_string(cps.size()));
    auto& local = map.patch[p];
    local.assign(static_cast<std::size_t>(n_u) * static_cast<std::size_t>(n_v), -1);
    for (int side = 0; side < 4; ++side) {
      const PatchSide& s = doc.sides[p][static_cast<std::size_t>(side)];
      const int m = side_count(side, n_u, n_v);
      for (int k = 0; k < m; ++k)
        local[static_cast<std::size_t>(side_control_point(side, k, n_u, n_v))] = map.curve[s.curve.index()][static_cast<std::size_t>(s.forward ? k : m - 1 - k)];
    }
    for (int i = 1; i + 1 < n_u; ++i)
      for (int jj = 1; jj + 1 < n_v; ++jj) local[static_cast<std::size_t>(i * n_v + jj)] = next++;
  }
  for (std::size_t c = 0; c < uses.size(); ++c)
    if (!map.curve[c].empty() && uses[c] == 0) r.fail("curves", "curve " + std::to_string(c) + " is a side of no patch");
  map.n_unknowns = static_cast<std::size_t>(next);

  // Control points: each shared one must be the same in every patch that has it.
  auto& unknowns = doc.network.unknowns;
  unknowns.assign(map.n_unknowns, Vec3::Zero());
  std::vector<std::pair<std::size_t, std::size_t>> set_by(map.n_unknowns, {n_patches, 0});  // (patch, index)
  for (std::size_t p = 0; p < n_patches; ++p) {
    const std::string where = at("patches", p) + ".control_points";
    const json& cps = patches[p]["control_points"];  // an array of n_u * n_v entries: checked with the sides
    const int n_u = map.n_u(p), n_v = map.n_v(p);
    std::vector<Vec3> points;
    points.reserve(cps.size());
    for (std::size_t a = 0; a < cps.size(); ++a) {
      const Vec3 x = r.point(cps[a], at(where, a));
      const auto g = static_cast<std::size_t>(map.patch[p][a]);
      if (set_by[g].first == n_patches) {
        unknowns[g] = x;
        set_by[g] = {p, a};
      } else if (unknowns[g] != x) {
        r.fail(at(where, a), "differs from the same shared control point patches[" + std::to_string(set_by[g].first) +
                                 "].control_points[" + std::to_string(set_by[g].second) + "]");
      }
      points.push_back(x);
    }
    if (one_count) doc.network.patches.push_back(BSplineSurface(degree, degree, knots, knots, std::move(points)));
    else doc.network.patches.push_back(BSplineSurface::clamped_uniform(degree, n_u, n_v, std::move(points)));
  }
  return doc;
}

void write_network_json(const std::filesystem::path& path, const PatchNetwork& network, const PatchSides& sides) {
  write_file_atomically(path, network_to_json(network, sides).dump() + "\n");
}

NetworkDocument read_network_json(const std::filesystem::path& path) {
  return network_from_json(read_json_file(path, "network file"), path.string());
}

}  // namespace meshfit
