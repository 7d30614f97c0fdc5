#include "meshfit/layout/layout_json.h"

#include <cmath>
#include <optional>

#include "meshfit/core/atomic_file.h"
#include "meshfit/core/error.h"
#include "meshfit/core/json_file.h"
#include "meshfit/layout/detail/curve_cut.h"
#include "meshfit/mesh/mesh_hash.h"

namespace meshfit {
namespace {

using nlohmann::json;

template <class Tag>
json id_json(Id<Tag> id) {
  return id.valid() ? json(id.value()) : json(nullptr);
}

json point_json(const SurfaceMesh& mesh, const SurfacePoint& p) {
  if (p.is_vertex()) return {{"v", p.vertex.value()}};
  return {{"e", {mesh.from_vertex(p.halfedge).value(), mesh.to_vertex(p.halfedge).value()}}, {"t", p.t}};
}

// Reading: every failure names the document and the entry ("curves[3].path[7]").
class Reader {
 public:
  Reader(const SurfaceMesh& base, const std::string& source) : base_(base), source_(source) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InvalidInputError(source_ + ": " + (where.empty() ? "" : where + ": ") + what);
  }

  const json& member(const json& object, const char* key, const std::string& where) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(where, std::string("missing key \"") + key + "\"");
    return *it;
  }

  const json& array(const json& object, const char* key, const std::string& where) const {
    const json& a = member(object, key, where);
    if (!a.is_array()) fail(where.empty() ? key : where + "." + key, "expected an array");
    return a;
  }

  std::int64_t integer(const json& j, const std::string& where, std::int64_t lo, std::int64_t hi) const {
    if (!j.is_number_integer()) fail(where, "expected an integer, found " + std::string(j.type_name()));
    if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
      fail(where, j.dump() + " is out of range (" + std::to_string(lo) + " to " + std::to_string(hi) + ")");
    const auto v = j.get<std::int64_t>();
    if (v < lo || v > hi) fail(where, std::to_string(v) + " is out of range (" + std::to_string(lo) + " to " + std::to_string(hi) + ")");
    return v;
  }

  //! An id in [0, n), or invalid for null when `nullable`.
  template <class I>
  I id(const json& object, const char* key, const std::string& where, std::size_t n, const char* kind, bool nullable) const {
    const std::string at = where + "." + key;
    const json& j = member(object, key, where);
    if (j.is_null()) {
      if (!nullable) fail(at, std::string("a ") + kind + " id is required");
      return I();
    }
    if (!j.is_number_integer()) fail(at, std::string("expected a ") + kind + " id, found " + j.type_name());
    if (n == 0 || (j.is_number_unsigned() && j.get<std::uint64_t>() >= n) || j.get<std::int64_t>() < 0 ||
        j.get<std::int64_t>() >= static_cast<std::int64_t>(n))
      fail(at, std::string(kind) + " id " + j.dump() + " is out of range (there are " + std::to_string(n) + " " + kind + "s)");
    return I(static_cast<typename I::value_type>(j.get<std::int64_t>()));
  }

  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "expected a number, found " + std::string(j.type_name()));
    return j.get<double>();
  }

  //! The entry's "id" must be its position; returns whether it is alive.
  bool entry(const json& e, const std::string& where, std::size_t index) const {
    if (!e.is_object()) fail(where, "expected an object, found " + std::string(e.type_name()));
    const std::int64_t id = integer(member(e, "id", where), where + ".id", 0, std::numeric_limits<std::int32_t>::max());
    if (static_cast<std::size_t>(id) != index)
      fail(where, "id " + std::to_string(id) + " is not its position " + std::to_string(index) + " (ids are positions in the array)");
    const auto alive = e.find("alive");
    if (alive == e.end()) return true;
    if (!alive->is_boolean()) fail(where + ".alive", "expected true or false");
    return alive->get<bool>();
  }

  Vertex vertex(const json& j, const std::string& where) const {
    return Vertex(static_cast<Vertex::value_type>(integer(j, where, 0, static_cast<std::int64_t>(base_.n_vertices()) - 1)));
  }

  SurfacePoint point(const json& j, const std::string& where) const {
    static const std::string expected = "expected {\"v\": vertex} or {\"e\": [from, to], \"t\": t}";
    if (!j.is_object()) fail(where, expected + ", found " + j.type_name());
    if (j.contains("v")) {
      if (j.size() != 1) fail(where, expected);
      return SurfacePoint::at_vertex(vertex(j["v"], where + ".v"));
    }
    if (!j.contains("e") || !j.contains("t") || j.size() != 2) fail(where, expected);
    const json& e = j["e"];
    if (!e.is_array() || e.size() != 2) fail(where + ".e", "expected [from, to]");
    const Vertex a = vertex(e[0], where + ".e[0]"), b = vertex(e[1], where + ".e[1]");
    const double t = number(j["t"], where + ".t");
    if (!(t > 0 && t < 1)) fail(where + ".t", "the edge parameter must be strictly between 0 and 1");
    if (const Halfedge h = detail::find_halfedge(base_, a, b); h.valid()) return SurfacePoint::on_edge(h, t);
    if (const Halfedge h = detail::find_halfedge(base_, b, a); h.valid()) return SurfacePoint::on_edge(h, 1 - t);
    fail(where + ".e", "the mesh has no edge between vertices " + std::to_string(a.value()) + " and " + std::to_string(b.value()));
  }

 private:
  const SurfaceMesh& base_;
  const std::string& source_;
};

}  // namespace

json layout_to_json(const PatchLayout& layout) {
  const SurfaceMesh& mesh = layout.base();
  json j;
  j["format"] = layout_format;
  j["mesh"] = {{"hash", mesh_hash(mesh)}, {"vertices", mesh.n_vertices()}, {"faces", mesh.n_faces()}};
  json& corners = j["corners"] = json::array();
  for (std::size_t i = 0; i < layout.corners().size(); ++i) {
    const LayoutCorner& c = layout.corners()[i];
    if (!c.alive) {
      corners.push_back({{"id", i}, {"alive", false}});
      continue;
    }
    json e = {{"id", i}, {"point", point_json(mesh, c.point)}};
    if (detail::point_problem(mesh, c.point).empty()) {
      const Vec3 p = c.point.position(mesh);
      e["position"] = {p.x(), p.y(), p.z()};
    }
    corners.push_back(std::move(e));
  }
  json& curves = j["curves"] = json::array();
  for (std::size_t i = 0; i < layout.curves().size(); ++i) {
    const Curve& c = layout.curves()[i];
    if (!c.alive) {
      curves.push_back({{"id", i}, {"alive", false}});
      continue;
    }
    json path = json::array();
    for (const SurfacePoint& p : c.path) path.push_back(point_json(mesh, p));
    curves.push_back({{"id", i},
                      {"start", id_json(c.start)},
                      {"end", id_json(c.end)},
                      {"left", id_json(c.left)},
                      {"right", id_json(c.right)},
                      {"left_prev", id_json(c.left_prev)},
                      {"left_next", id_json(c.left_next)},
                      {"right_prev", id_json(c.right_prev)},
                      {"right_next", id_json(c.right_next)},
                      {"path", std::move(path)}});
  }
  json& patches = j["patches"] = json::array();
  for (std::size_t i = 0; i < layout.patches().size(); ++i) {
    const Patch& p = layout.patches()[i];
    if (!p.alive) {
      patches.push_back({{"id", i}, {"alive", false}});
      continue;
    }
    json sides = json::array();
    for (const PatchSide& s : p.sides) sides.push_back({id_json(s.curve), s.forward});
    patches.push_back({{"id", i}, {"sides", std::move(sides)}});
  }
  if (!layout.user_corners.empty()) {
    json& user = j["user_corners"] = json::array();
    for (const Vec3& p : layout.user_corners) user.push_back({p.x(), p.y(), p.z()});
  }
  return j;
}

PatchLayout layout_from_json(const json& j, std::shared_ptr<const SurfaceMesh> base, const std::string& source) {
  if (!base) throw InvalidInputError(source + ": no mesh to read the layout for");
  const SurfaceMesh& mesh = *base;
  const Reader r(mesh, source);
  if (!j.is_object()) r.fail("", std::string("expected a JSON object (a meshfit layout), found ") + j.type_name());

  // 1. Format and mesh.
  const auto format = j.find("format");
  if (format == j.end()) r.fail("", std::string("no \"format\" key: not a meshfit layout (expected \"") + layout_format + "\")");
  if (!format->is_string() || format->get<std::string>() != layout_format)
    r.fail("format", format->dump() + " is not a format this version reads (expected \"" + layout_format + "\")");
  const json& m = r.member(j, "mesh", "");
  if (!m.is_object()) r.fail("mesh", "expected an object");
  const json& hash = r.member(m, "hash", "mesh");
  if (!hash.is_string()) r.fail("mesh.hash", "expected a string");
  const std::int64_t n_vertices = r.integer(r.member(m, "vertices", "mesh"), "mesh.vertices", 0, std::numeric_limits<std::int64_t>::max());
  const std::int64_t n_faces = r.integer(r.member(m, "faces", "mesh"), "mesh.faces", 0, std::numeric_limits<std::int64_t>::max());
  const std::string have = mesh_hash(mesh);
  if (hash.get<std::string>() != have || static_cast<std::size_t>(n_vertices) != mesh.n_vertices() ||
      static_cast<std::size_t>(n_faces) != mesh.n_faces())
    r.fail("", "the layout belongs to another mesh: it was made for a mesh with hash " + hash.get<std::string>() + " (" +
                   std::to_string(n_vertices) + " vertices, " + std::to_string(n_faces) + " faces), this mesh has hash " + have +
                   " (" + std::to_string(mesh.n_vertices()) + " vertices, " + std::to_string(mesh.n_faces()) + " faces)");

  // 2. Elements; the arrays' sizes fix the id ranges.
  const json& corners = r.array(j, "corners", "");
  const json& curves = r.array(j, "curves", "");
  const json& patches = r.array(j, "patches", "");
  LayoutTables tables;
  tables.corners.resize(corners.size());
  tables.curves.resize(curves.size());
  tables.patches.resize(patches.size());

  for (std::size_t i = 0; i < corners.size(); ++i) {
    const std::string where = "corners[" + std::to_string(i) + "]";
    const json& e = corners[i];
    LayoutCorner& c = tables.corners[i];
    c.alive = r.entry(e, where, i);
    if (!c.alive) continue;
    // Written like a path point; files from before corners could lie inside edges have "vertex".
    if (e.contains("vertex") && e.contains("point")) r.fail(where, "has both \"point\" and \"vertex\"");
    if (e.contains("vertex")) c.point = SurfacePoint::at_vertex(r.vertex(e["vertex"], where + ".vertex"));
    else c.point = canonical_point(mesh, r.point(r.member(e, "point", where), where + ".point"));
    if (const auto pos = e.find("position"); pos != e.end()) {
      if (!pos->is_array() || pos->size() != 3) r.fail(where + ".position", "expected [x, y, z]");
      const Vec3 p(r.number((*pos)[0], where + ".position[0]"), r.number((*pos)[1], where + ".position[1]"),
                   r.number((*pos)[2], where + ".position[2]"));
      // Exact for a vertex; an edge point's position is recomputed from t, so allow rounding.
      const Vec3 want = c.point.position(mesh);
      const double tolerance = c.point.is_vertex() ? 0.0 : 1e-12 * (1 + want.cwiseAbs().maxCoeff());
      if (!((p - want).cwiseAbs().maxCoeff() <= tolerance))
        r.fail(where, "position " + detail::format_position(p) + " is not the position " + detail::format_position(want) +
                          " of its point");
    }
  }

  struct MissingWings {
    bool left_prev, left_next, right_prev, right_next;
  };
  std::vector<MissingWings> missing(curves.size(), {false, false, false, false});
  bool any_missing = false;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const std::string where = "curves[" + std::to_string(i) + "]";
    const json& e = curves[i];
    Curve& c = tables.curves[i];
    c.alive = r.entry(e, where, i);
    if (!c.alive) continue;
    c.start = r.id<CornerId>(e, "start", where, corners.size(), "corner", false);
    c.end = r.id<CornerId>(e, "end", where, corners.size(), "corner", false);
    c.left = r.id<PatchId>(e, "left", where, patches.size(), "patch", true);
    c.right = r.id<PatchId>(e, "right", where, patches.size(), "patch", true);
    auto wing = [&](const char* key, CurveId& out, bool& absent) {
      absent = !e.contains(key);
      any_missing |= absent;
      if (!absent) out = r.id<CurveId>(e, key, where, curves.size(), "curve", true);
    };
    wing("left_prev", c.left_prev, missing[i].left_prev);
    wing("left_next", c.left_next, missing[i].left_next);
    wing("right_prev", c.right_prev, missing[i].right_prev);
    wing("right_next", c.right_next, missing[i].right_next);
    const json& path = r.array(e, "path", where);
    c.path.reserve(path.size());
    for (std::size_t k = 0; k < path.size(); ++k) c.path.push_back(r.point(path[k], where + ".path[" + std::to_string(k) + "]"));
  }

  for (std::size_t i = 0; i < patches.size(); ++i) {
    const std::string where = "patches[" + std::to_string(i) + "]";
    const json& e = patches[i];
    Patch& p = tables.patches[i];
    p.alive = r.entry(e, where, i);
    if (!p.alive) continue;
    const json& sides = r.array(e, "sides", where);
    for (std::size_t k = 0; k < sides.size(); ++k) {
      const std::string at = where + ".sides[" + std::to_string(k) + "]";
      const json& s = sides[k];
      if (!s.is_array() || s.size() != 2 || !s[1].is_boolean()) r.fail(at, "expected [curve, forward]");
      const std::int64_t k_id = r.integer(s[0], at + "[0]", 0, static_cast<std::int64_t>(curves.size()) - 1);
      p.sides.push_back({CurveId(static_cast<CurveId::value_type>(k_id)), s[1].get<bool>()});
    }
  }

  std::vector<Vec3> user_corners;
  if (const auto user = j.find("user_corners"); user != j.end()) {
    if (!user->is_array()) r.fail("user_corners", "expected an array of [x, y, z]");
    for (std::size_t i = 0; i < user->size(); ++i) {
      const std::string where = "user_corners[" + std::to_string(i) + "]";
      const json& p = (*user)[i];
      if (!p.is_array() || p.size() != 3) r.fail(where, "expected [x, y, z]");
      user_corners.emplace_back(r.number(p[0], where + "[0]"), r.number(p[1], where + "[1]"), r.number(p[2], where + "[2]"));
    }
  }

  // 3. Wings left out are derived from the patches.
  if (any_missing) {
    PatchLayout derived = PatchLayout::adopt(base, tables);
    derived.update_wings();
    for (std::size_t i = 0; i < curves.size(); ++i) {
      Curve& c = tables.curves[i];
      const Curve& d = derived.curves()[i];
      if (missing[i].left_prev) c.left_prev = d.left_prev;
      if (missing[i].left_next) c.left_next = d.left_next;
      if (missing[i].right_prev) c.right_prev = d.right_prev;
      if (missing[i].right_next) c.right_next = d.right_next;
    }
  }

  PatchLayout layout = PatchLayout::adopt(std::move(base), std::move(tables));
  layout.user_corners = std::move(user_corners);

  // 4. The result must be a valid layout.
  const auto violations = validate_layout(layout);
  if (!violations.empty()) {
    std::string message = source + ": not a valid layout (" + std::to_string(violations.size()) + " problem" +
                          (violations.size() == 1 ? "" : "s") + "):";
    for (const auto& v : violations) message += "\n  - " + v.message;
    throw InvalidInputError(message);
  }
  return layout;
}

std::string layout_to_text(const PatchLayout& layout) {
  const json j = layout_to_json(layout);
  std::string out = "{\n \"format\": " + j.at("format").dump() + ",\n \"mesh\": " + j.at("mesh").dump();
  for (const char* key : {"corners", "curves", "patches", "user_corners"}) {
    if (!j.contains(key)) continue;
    const json& a = j.at(key);
    out += ",\n \"" + std::string(key) + "\": [";
    for (std::size_t i = 0; i < a.size(); ++i) out += (i == 0 ? "\n  " : ",\n  ") + a[i].dump();
    out += a.empty() ? "]" : "\n ]";
  }
  return out + "\n}\n";
}

void save_layout(const std::filesystem::path& path, const PatchLayout& layout) {
  write_file_atomically(path, layout_to_text(layout));
}

PatchLayout load_layout(const std::filesystem::path& path, std::shared_ptr<const SurfaceMesh> base) {
  return layout_from_json(read_json_file(path, "layout file"), std::move(base), path.string());
}

}  // namespace meshfit
