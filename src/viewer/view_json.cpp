#include "viewer/view_json.h"

#include <limits>

#include "meshfit/core/fnv1a.h"
#include "meshfit/core/palette.h"
#include "meshfit/layout/edit_corner.h"
#include "meshfit/layout/edit_user_corners.h"
#include "meshfit/mesh/topology.h"
#include "viewer/array_bundle.h"
#include "viewer/base64.h"

namespace meshfit::view {

std::string positions_b64(std::span<const Vec3> positions) {
  std::vector<double> xyz;
  xyz.reserve(3 * positions.size());
  for (const Vec3& p : positions) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  return base64_float32(xyz);
}

std::string triangles_b64(const SurfaceMesh& mesh) {
  std::vector<std::uint32_t> idx;
  idx.reserve(3 * mesh.n_faces());
  for (const auto& t : mesh.triangles())
    for (const std::int32_t v : t) idx.push_back(static_cast<std::uint32_t>(v));
  return base64_uint32(idx);
}

namespace {

nlohmann::json point_json(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

nlohmann::json id_json(std::int32_t id) { return id >= 0 ? nlohmann::json(id) : nlohmann::json(nullptr); }

nlohmann::json color_json(const Rgb8& c) { return {c[0], c[1], c[2]}; }

//! Per patch id: number of cut faces and their area.
struct PatchMeasures {
  std::vector<std::size_t> faces;
  std::vector<double> area;
};

PatchMeasures measure_patches(const ViewState& state) {
  PatchMeasures m{std::vector<std::size_t>(state.layout.patches().size()), std::vector<double>(state.layout.patches().size())};
  for (std::size_t f = 0; f < state.cut.mesh.n_faces(); ++f) {
    const PatchId p = state.cut.face_patch[f];
    if (!p.valid()) continue;
    ++m.faces[p.index()];
    m.area[p.index()] += state.cut.mesh.face_area(Face(f));
  }
  return m;
}

nlohmann::json patch_json(const ViewState& state, PatchId p, const PatchMeasures& m) {
  const PatchLayout& layout = state.layout;
  const Patch& patch = layout.patch(p);
  nlohmann::json sides = nlohmann::json::array(), corners = nlohmann::json::array(), neighbours = nlohmann::json::array();
  for (const PatchSide& s : patch.sides) {
    sides.push_back({{"curve", s.curve.value()}, {"forward", s.forward}});
    corners.push_back(layout.side_start(s).value());
    const Curve& k = layout.curve(s.curve);
    const PatchId other = k.left == p ? k.right : k.left;
    neighbours.push_back(id_json(other.value()));
  }
  return {{"id", p.value()},
          {"kind", patch.is_triangle() ? "triangle" : patch.is_quad() ? "quad" : "other"},
          {"sides", sides},
          {"corners", corners},
          {"neighbours", neighbours},
          {"faces", m.faces[p.index()]},
          {"area", m.area[p.index()]},
          {"color", color_json(patch_color(p.index(), patch.is_triangle()))}};
}

}  // namespace

std::string mesh_facing(const SurfaceMesh& mesh) {
  const FaceComponents components = face_components(mesh);
  std::vector<double> volume(components.count, 0.0);
  std::vector<Vec3> origin(components.count);
  std::vector<bool> seen(components.count, false), closed(components.count, true);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const std::size_t c = static_cast<std::size_t>(components.component[f]);
    const auto& t = mesh.triangles()[f];
    const Vec3& a = mesh.position(Vertex(t[0]));
    if (!seen[c]) origin[c] = a, seen[c] = true;  // volumes about a point of the component, for precision
    volume[c] += (a - origin[c]).dot((mesh.position(Vertex(t[1])) - origin[c]).cross(mesh.position(Vertex(t[2])) - origin[c]));
    for (int i = 0; i < 3; ++i)
      if (mesh.is_boundary(mesh.halfedge(Face(f), i))) closed[c] = false;
  }
  bool outward = components.count > 0, inward = components.count > 0;
  for (std::size_t c = 0; c < components.count; ++c) {
    outward = outward && closed[c] && volume[c] > 0;
    inward = inward && closed[c] && volume[c] < 0;
  }
  return outward ? "outward" : inward ? "inward" : "both";
}

nlohmann::json mesh_json(const SurfaceMesh& mesh, const std::string& hash) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : mesh.positions()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (mesh.n_vertices() == 0) lo = hi = Vec3::Zero();
  return {{"hash", hash},
          {"facing", mesh_facing(mesh)},
          {"vertices", mesh.n_vertices()},
          {"faces", mesh.n_faces()},
          {"positions", positions_b64(mesh.positions())},
          {"triangles", triangles_b64(mesh)},
          {"bbox", {{"min", point_json(lo)}, {"max", point_json(hi)}, {"diagonal", (hi - lo).norm()}}}};
}

nlohmann::json tiles_json(const ViewState& state) {
  const TilePartition& tiles = *state.tiles;
  std::vector<std::int32_t> face_tile;
  face_tile.reserve(tiles.tile_of_face.size());
  for (const TileId t : tiles.tile_of_face) face_tile.push_back(t.value());
  nlohmann::json colors = nlohmann::json::array(), sites = nlohmann::json::array();
  for (std::size_t t = 0; t < tiles.n_tiles(); ++t) {
    colors.push_back(color_json(tile_color(t)));
    const CornerId c = t < state.corner_of_tile.size() ? state.corner_of_tile[t] : CornerId();
    sites.push_back({{"tile", t},
                     {"face", tiles.corners[t].face.value()},
                     {"reason", corner_reason_name(tiles.corners[t].reason)},
                     {"corner", id_json(c.value())}});
  }
  return {{"hash", state.mesh_hash}, {"tiles_hash", tiles_hash(state)}, {"tiles", tiles.n_tiles()}, {"face_tile", base64_int32(face_tile)}, {"colors", colors}, {"sites", sites}};
}

std::string tiles_hash(const ViewState& state) {
  if (!state.tiles) return "";
  // FNV-1a over the tile count and every face's tile.
  Fnv1a h;
  h.add(state.tiles->n_tiles(), 4);
  for (const TileId t : state.tiles->tile_of_face) h.add(static_cast<std::uint32_t>(t.value()), 4);
  return hex16(h.value());
}

std::string layout_view_bundle(const ViewState& state) {
  const PatchLayout& layout = state.layout;
  const SurfaceMesh& mesh = *state.mesh;

  // Which layout corners stand for user corners (edit_user_corners.h).
  std::vector<bool> user(layout.corners().size(), false);
  nlohmann::json user_corners = nlohmann::json::array();
  const std::vector<CornerId> user_corner_id = user_corner_ids(layout);
  for (std::size_t i = 0; i < state.layout.user_corners.size(); ++i) {
    const CornerId c = user_corner_id[i];
    if (c.valid()) user[c.index()] = true;
    user_corners.push_back({{"index", i}, {"at", point_json(state.layout.user_corners[i])}, {"corner", id_json(c.value())}});
  }

  nlohmann::json corners = nlohmann::json::array();
  for (std::size_t c = 0; c < layout.corners().size(); ++c) {
    if (!layout.corners()[c].alive) continue;
    const SurfacePoint& p = layout.corners()[c].point;
    corners.push_back({{"id", c}, {"vertex", p.is_vertex() ? nlohmann::json(p.vertex.value()) : nlohmann::json(nullptr)},
                       {"position", point_json(p.position(mesh))}, {"user", bool(user[c])}});
  }

  const SurfaceMesh& cut = state.cut.mesh;
  nlohmann::json curves = nlohmann::json::array();
  std::vector<double> curve_points;
  for (std::size_t k = 0; k < layout.curves().size(); ++k) {
    const Curve& curve = layout.curves()[k];
    if (!curve.alive) continue;
    const std::size_t first = curve_points.size() / 3;
    double length = 0;
    const Vec3* last = nullptr;
    for (const Vertex v : state.cut.curve_vertices[k]) {
      const Vec3& p = cut.position(v);
      if (last) length += (p - *last).norm();
      last = &p;
      curve_points.insert(curve_points.end(), {p.x(), p.y(), p.z()});
    }
    curves.push_back({{"id", k},
                      {"start", curve.start.value()},
                      {"end", curve.end.value()},
                      {"left", id_json(curve.left.value())},
                      {"right", id_json(curve.right.value())},
                      {"boundary", curve.on_mesh_boundary()},
                      {"length", length},
                      {"points", {first, curve_points.size() / 3 - first}}});
  }

  const PatchMeasures measures = measure_patches(state);
  nlohmann::json patches = nlohmann::json::array();
  for (std::size_t p = 0; p < layout.patches().size(); ++p)
    if (layout.patches()[p].alive) patches.push_back(patch_json(state, PatchId(p), measures));

  std::vector<std::int32_t> face_patch;
  face_patch.reserve(state.cut.face_patch.size());
  for (const PatchId p : state.cut.face_patch) face_patch.push_back(p.value());
  // The cut keeps the mesh's vertices with their indices; only the ones it adds are sent.
  const std::size_t base = mesh.n_vertices();
  std::vector<double> added;
  added.reserve(3 * (cut.n_vertices() - base));
  for (std::size_t v = base; v < cut.n_vertices(); ++v) {
    const Vec3& p = cut.position(Vertex(v));
    added.insert(added.end(), {p.x(), p.y(), p.z()});
  }
  // The cut's faces are the mesh's in order, each face a curve crosses replaced by the triangles
  // it is split into: only those are sent.
  std::vector<std::uint32_t> split_faces, split_ends, split_triangles;
  const auto& tris = cut.triangles();
  for (std::size_t f = 0; f < cut.n_faces();) {
    const Face origin = state.cut.face_origin[f];
    std::size_t end = f + 1;
    while (end < cut.n_faces() && state.cut.face_origin[end] == origin) ++end;
    if (end - f == 1 && tris[f] == mesh.triangles()[origin.index()]) {
      f = end;
      continue;
    }
    split_faces.push_back(static_cast<std::uint32_t>(origin.index()));
    for (; f < end; ++f)
      for (const std::int32_t v : tris[f]) split_triangles.push_back(static_cast<std::uint32_t>(v));
    split_ends.push_back(static_cast<std::uint32_t>(split_triangles.size() / 3));
  }

  ArrayBundle bundle;
  bundle.add_float32("curve_points", curve_points);
  bundle.add_float32("cut_added_positions", added);
  bundle.add_uint32("cut_split_faces", split_faces);
  bundle.add_uint32("cut_split_ends", split_ends);
  bundle.add_uint32("cut_split_triangles", split_triangles);
  bundle.add_int32("cut_face_patch", face_patch);
  return bundle.bytes({{"hash", state.mesh_hash},
                       {"tiles_hash", tiles_hash(state)},
                       {"corners", corners},
                       {"user_corners", user_corners},
                       {"curves", curves},
                       {"patches", patches},
                       {"cut", {{"vertices", cut.n_vertices()}, {"base_vertices", base}, {"faces", cut.n_faces()}}}});
}

nlohmann::json patch_json(const ViewState& state, PatchId p) { return patch_json(state, p, measure_patches(state)); }

nlohmann::json corner_region_json(const ViewState& state, CornerId c) {
  const CornerMoveRegion region = corner_move_region(state.layout, c);
  std::vector<std::uint32_t> ids;
  ids.reserve(region.vertices.size());
  for (const Vertex v : region.vertices) ids.push_back(static_cast<std::uint32_t>(v.index()));
  return {{"corner", c.value()}, {"on_boundary", region.on_boundary}, {"count", ids.size()}, {"vertices", base64_uint32(ids)}};
}

}  // namespace meshfit::view
