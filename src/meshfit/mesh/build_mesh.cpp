#include "meshfit/mesh/build_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <sstream>

#include "meshfit/core/error.h"
#include "meshfit/mesh/detail/connectivity.h"
#include "meshfit/mesh/triangulate_polygon.h"

namespace meshfit {

const char* problem_name(MeshProblem kind) {
  switch (kind) {
    case MeshProblem::empty_mesh: return "empty_mesh";
    case MeshProblem::non_finite_coordinate: return "non_finite_coordinate";
    case MeshProblem::index_out_of_range: return "index_out_of_range";
    case MeshProblem::too_few_vertices: return "too_few_vertices";
    case MeshProblem::repeated_vertex: return "repeated_vertex";
    case MeshProblem::polygon: return "polygon";
    case MeshProblem::coincident_vertices: return "coincident_vertices";
    case MeshProblem::zero_area_face: return "zero_area_face";
    case MeshProblem::duplicate_face: return "duplicate_face";
    case MeshProblem::non_manifold_edge: return "non_manifold_edge";
    case MeshProblem::inconsistent_orientation: return "inconsistent_orientation";
    case MeshProblem::non_orientable: return "non_orientable";
    case MeshProblem::inward_orientation: return "inward_orientation";
    case MeshProblem::non_manifold_vertex: return "non_manifold_vertex";
    case MeshProblem::isolated_vertex: return "isolated_vertex";
    case MeshProblem::several_components: return "several_components";
  }
  return "unknown";
}

bool BuildResult::usable() const {
  return std::none_of(problems.begin(), problems.end(),
                      [](const ProblemReport& p) { return p.action == ProblemAction::refused; });
}

std::string BuildResult::refusal() const {
  std::string s;
  for (const auto& p : problems)
    if (p.action == ProblemAction::refused) {
      if (!s.empty()) s += "\n";
      s += p.message;
    }
  return s;
}

namespace {

constexpr std::size_t max_examples = 5;
using Tri = std::array<std::int32_t, 3>;

// Collects occurrences of one kind of problem, then turns them into a report.
struct Tally {
  std::size_t count = 0;
  std::vector<std::size_t> first;
  void add(std::size_t where) {
    ++count;
    if (first.size() < max_examples) first.push_back(where);
  }
};

class Reporter {
 public:
  explicit Reporter(const PolygonSoup& soup) : soup_(soup) {}

  // `what` completes "<file>: N <what>"; the examples are soup faces (or vertices with `vertices`).
  void add(MeshProblem kind, ProblemAction action, const Tally& t, const std::string& what, const std::string& done,
           bool vertices = false) {
    if (t.count == 0) return;
    std::ostringstream s;
    s << soup_.source << ": " << t.count << " " << what;
    if (!t.first.empty()) {
      s << " (first: ";
      for (std::size_t i = 0; i < t.first.size(); ++i) {
        if (i) s << ", ";
        if (vertices) {
          const Vec3& x = soup_.positions[t.first[i]];
          s << "vertex " << t.first[i] << " at (" << x.x() << ", " << x.y() << ", " << x.z() << ")";
        }
        else s << soup_.where(t.first[i]);
      }
      s << (t.count > t.first.size() ? ", ..." : "") << ")";
    }
    if (!done.empty()) s << "; " << done;
    problems_.push_back({kind, action, t.count, t.first, s.str()});
  }
  // Adds `text` to the message of the problem of `kind` reported last.
  void append(MeshProblem kind, const std::string& text) {
    for (auto p = problems_.rbegin(); p != problems_.rend(); ++p)
      if (p->kind == kind) {
        p->message += text;
        return;
      }
  }
  std::vector<ProblemReport> take() {
    std::stable_sort(problems_.begin(), problems_.end(),
                     [](const ProblemReport& a, const ProblemReport& b) { return a.kind < b.kind; });
    return std::move(problems_);
  }
  bool refused() const {
    return std::any_of(problems_.begin(), problems_.end(),
                       [](const ProblemReport& p) { return p.action == ProblemAction::refused; });
  }

 private:
  const PolygonSoup& soup_;
  std::vector<ProblemReport> problems_;
};

std::string plural(std::size_t n, const char* one, const char* many) { return n == 1 ? one : many; }

// Exact duplicates of positions become one vertex: the representative of each vertex is the first
// vertex (smallest index) at the same position (== on every coordinate, so -0 and 0 are one).
// Open addressing on the coordinates' bits.
std::vector<std::int64_t> merge_coincident(const std::vector<Vec3>& p, std::size_t& merged) {
  auto bits = [](double d) {
    if (d == 0.0) d = 0.0;
    std::uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    return u;
  };
  auto mix = [](std::uint64_t x) {  // splitmix64's finalizer
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  };
  std::size_t size = 16;
  while (size < 2 * p.size()) size *= 2;
  std::vector<std::int64_t> table(size, -1);
  std::vector<std::int64_t> rep(p.size());
  merged = 0;
  for (std::size_t v = 0; v < p.size(); ++v) {
    const Vec3& x = p[v];
    std::size_t slot = mix(bits(x.x()) ^ mix(bits(x.y()) ^ mix(bits(x.z())))) & (size - 1);
    while (true) {
      const std::int64_t w = table[slot];
      if (w < 0) {
        table[slot] = static_cast<std::int64_t>(v);
        rep[v] = static_cast<std::int64_t>(v);
        break;
      }
      if (p[static_cast<std::size_t>(w)] == x) {
        rep[v] = w;
        ++merged;
        break;
      }
      slot = (slot + 1) & (size - 1);
    }
  }
  return rep;
}

// Triangles that must be reversed (swap of corners 1 and 2) and the opposite halfedges along:
// halfedge i of a reversed triangle is its old halfedge 2 - i.
void reverse_triangles(std::vector<Tri>& tris, std::vector<std::int32_t>& opp, const std::vector<char>& reverse) {
  auto moved = [&](std::int32_t h) { return reverse[static_cast<std::size_t>(h / 3)] ? h - h % 3 + 2 - h % 3 : h; };
  std::vector<std::int32_t> old = opp;
  for (std::size_t f = 0; f < tris.size(); ++f) {
    if (reverse[f]) std::swap(tris[f][1], tris[f][2]);
    for (std::int32_t i = 0; i < 3; ++i) {
      const auto h = static_cast<std::int32_t>(3 * f) + i;
      const auto o = old[static_cast<std::size_t>(h)];
      opp[static_cast<std::size_t>(moved(h))] = o < 0 ? -1 : moved(o);
    }
  }
}

// One build, pass by pass. Each pass reads the state the passes before it left and adds its
// problems to `report`; a pass that returns false has refused the soup (the build stops there).
struct MeshBuild {
  MeshBuild(const PolygonSoup& s, const BuildOptions& o)
      : soup(s), options(o), report(s), n_soup_faces(s.n_faces()), n_soup_vertices(static_cast<std::int64_t>(s.n_vertices())) {}

  const PolygonSoup& soup;
  const BuildOptions& options;
  Reporter report;
  const std::size_t n_soup_faces;
  const std::int64_t n_soup_vertices;
  std::vector<std::int64_t> rep;  // per soup vertex, its representative; empty: every vertex is its own
  std::vector<Tri> tris;
  std::vector<std::size_t> tri_origin;   // per triangle, its soup face
  detail::EdgeMatch match;               // of `tris`, until orient_consistently takes its partners
  std::vector<std::size_t> vertex_origin;  // per mesh vertex, its soup vertex
  std::size_t n_used_vertices = 0;       // vertices after drop_isolated_vertices, before any split
  std::vector<std::int32_t> opp;         // opposite halfedges; stays valid through the vertex splits
  std::vector<std::int32_t> face_component;
  std::size_t n_components = 0;
  std::vector<detail::VertexStart> starts;

  std::int64_t rep_of(std::int64_t v) const { return rep.empty() ? v : rep[static_cast<std::size_t>(v)]; }

  // The result of a refused build: its problems only.
  BuildResult refused() {
    BuildResult result;
    result.problems = report.take();
    return result;
  }

  BuildResult refuse_empty_soup() {
    report.add(MeshProblem::empty_mesh, ProblemAction::refused, Tally{1, {}},
               std::string("mesh is empty: no faces (") + std::to_string(soup.n_vertices()) + " vertices)", "", false);
    BuildResult result = refused();
    const std::size_t n = soup.n_vertices();
    result.problems.front().message =
        n == 0 ? soup.source + ": the mesh is empty: it has no vertices and no faces"
               : soup.source + ": the mesh is empty: it has no faces, only " + std::to_string(n) + plural(n, " vertex", " vertices") +
                     " (a point cloud, not a surface); meshfit fits surfaces given as triangles or polygons: mesh the points first "
                     "(surface reconstruction)";
    return result;
  }

  // 1. Indices in range and finite coordinates: nothing else can be checked without them.
  //    First the whole index array and every position at once; face by face only when that fails.
  bool check_indices_and_coordinates() {
    const bool soup_clean = [&] {
      const auto [lo, hi] = std::minmax_element(soup.face_indices.begin(), soup.face_indices.end());
      if (soup.face_indices.empty() || *lo < 0 || *hi >= n_soup_vertices) return false;
      for (std::size_t f = 0; f < n_soup_faces; ++f)
        if (soup.face_offsets[f + 1] - soup.face_offsets[f] < 3) return false;
      return std::all_of(soup.positions.begin(), soup.positions.end(), [](const Vec3& x) { return x.allFinite(); });
    }();
    if (!soup_clean) {
      Tally out_of_range, non_finite, too_few;
      for (std::size_t f = 0; f < n_soup_faces; ++f) {
        const auto face = soup.face(f);
        if (face.size() < 3) too_few.add(f);
        bool bad_index = false, bad_point = false;
        for (auto v : face) {
          if (v < 0 || v >= n_soup_vertices) bad_index = true;
          else if (!soup.positions[static_cast<std::size_t>(v)].allFinite()) bad_point = true;
        }
        if (bad_index) out_of_range.add(f);
        if (bad_point) non_finite.add(f);
      }
      report.add(MeshProblem::index_out_of_range, ProblemAction::refused, out_of_range,
                 plural(out_of_range.count, "face names", "faces name") +
                     std::string(" a vertex index outside 0..") + std::to_string(std::max<std::int64_t>(0, n_soup_vertices - 1)),
                 "");
      report.add(MeshProblem::non_finite_coordinate, ProblemAction::refused, non_finite,
                 plural(non_finite.count, "face uses", "faces use") + std::string(" a vertex with a NaN or infinite coordinate"), "");
      report.add(MeshProblem::too_few_vertices, ProblemAction::repaired, too_few,
                 plural(too_few.count, "face has", "faces have") + std::string(" fewer than 3 vertices"), "dropped");
      if (report.refused()) return false;
    }
    return true;
  }

  // 2. Coincident vertices (STL): one vertex per position.
  void merge_coincident_vertices() {
    const bool merge = options.merge_coincident_vertices.value_or(soup.merge_coincident_vertices);
    if (merge) {
      std::size_t merged = 0;
      rep = merge_coincident(soup.positions, merged);
      Tally t;
      t.count = merged;
      report.add(MeshProblem::coincident_vertices, ProblemAction::repaired, t,
                 plural(merged, "vertex coincides", "vertices coincide") + std::string(" with an earlier one"),
                 "merged", true);
    }
  }

  // 3. Faces to triangles: remove repeated vertices, triangulate polygons, drop zero-area triangles.
  void triangulate_faces() {
    // One triangle per corner beyond the second of each face; exact for a triangle soup.
    const std::size_t n_corners = soup.face_indices.size();
    tris.reserve(n_corners > 2 * n_soup_faces ? n_corners - 2 * n_soup_faces : 0);
    tri_origin.reserve(tris.capacity());
    Tally repeated_fixed, repeated_dropped, polygons, zero_area;
    auto keep = [&](const Tri& t, std::size_t f) {
      const Vec3& a = soup.positions[static_cast<std::size_t>(t[0])];
      const Vec3& b = soup.positions[static_cast<std::size_t>(t[1])];
      const Vec3& c = soup.positions[static_cast<std::size_t>(t[2])];
      const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
      const double cross = (b - a).cross(c - a).norm();
      if (!(cross > 1e-12 * longest2)) {
        zero_area.add(f);
        return;
      }
      tris.push_back(t);
      tri_origin.push_back(f);
    };
    std::vector<std::int64_t> poly, cleaned, sorted;
    std::vector<Tri> poly_tris;
    for (std::size_t f = 0; f < n_soup_faces; ++f) {
      const auto face = soup.face(f);
      if (face.size() < 3) continue;
      if (face.size() == 3) {
        // The common case: a triangle with three different corners.
        const std::int64_t a = rep_of(face[0]), b = rep_of(face[1]), c = rep_of(face[2]);
        if (a != b && b != c && c != a) {
          keep({static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), static_cast<std::int32_t>(c)}, f);
          continue;
        }
      }
      poly.clear();
      for (auto v : face) poly.push_back(rep_of(v));
      // Consecutive repeats (cyclically) are removed; any repeat left makes the face unusable.
      cleaned.clear();
      for (std::size_t i = 0; i < poly.size(); ++i)
        if (poly[i] != poly[(i + 1) % poly.size()]) cleaned.push_back(poly[i]);
      bool repeats = cleaned.size() != poly.size();
      bool still_repeats = false;
      if (cleaned.size() > 3) {
        sorted.assign(cleaned.begin(), cleaned.end());
        std::sort(sorted.begin(), sorted.end());
        still_repeats = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
      } else if (cleaned.size() == 3) {
        still_repeats = cleaned[0] == cleaned[2];  // consecutive pairs differ already
      }
      if (repeats || still_repeats) {
        if (cleaned.size() < 3 || still_repeats) {
          repeated_dropped.add(f);
          continue;
        }
        repeated_fixed.add(f);
      }
      poly_tris.clear();
      if (cleaned.size() == 3) {
        poly_tris.push_back({static_cast<std::int32_t>(cleaned[0]), static_cast<std::int32_t>(cleaned[1]),
                             static_cast<std::int32_t>(cleaned[2])});
      } else {
        polygons.add(f);
        triangulate_polygon(soup.positions, cleaned, poly_tris);
      }
      for (const Tri& t : poly_tris) keep(t, f);
    }
    report.add(MeshProblem::repeated_vertex, ProblemAction::repaired, repeated_fixed,
               plural(repeated_fixed.count, "face names", "faces name") + std::string(" a vertex twice in a row"),
               "the repeat was removed");
    report.add(MeshProblem::repeated_vertex, ProblemAction::repaired, repeated_dropped,
               plural(repeated_dropped.count, "face repeats a vertex", "faces repeat a vertex") +
                   std::string(" so that fewer than 3 distinct corners or a self-touching polygon remain"),
               "dropped");
    report.add(MeshProblem::polygon, ProblemAction::repaired, polygons,
               plural(polygons.count, "face has", "faces have") + std::string(" more than 3 sides"), "triangulated");
    report.add(MeshProblem::zero_area_face, ProblemAction::repaired, zero_area,
               plural(zero_area.count, "triangle has", "triangles have") + std::string(" zero area"), "dropped");
  }

  // 4. Edges matched once (a counting sort by vertex), then duplicate faces (same vertex set,
  //    either orientation): keep the first. Two triangles that share two edges are duplicates; so
  //    are two on an edge with 3+ halfedges whose third vertices agree. Dropping faces means
  //    matching again (rare).
  void drop_duplicate_faces() {
    match = detail::match_edges(soup.n_vertices(), tris);
    std::vector<char> drop;
    auto mark = [&](std::int32_t f, std::int32_t g) {
      if (drop.empty()) drop.assign(tris.size(), 0);
      drop[static_cast<std::size_t>(std::max(f, g))] = 1;
    };
    const auto n_tris = static_cast<std::int32_t>(tris.size());
    for (std::int32_t f = 0; f < n_tris; ++f) {
      const std::int32_t* p = &match.partner[static_cast<std::size_t>(3 * f)];
      const std::int32_t g0 = p[0] < 0 ? -1 : p[0] / 3, g1 = p[1] < 0 ? -2 : p[1] / 3, g2 = p[2] < 0 ? -3 : p[2] / 3;
      if (g0 == g1 || g0 == g2) mark(f, g0);
      else if (g1 == g2) mark(f, g1);
    }
    auto third = [&](std::int32_t h) { return detail::tail_vertex(tris, detail::prev_halfedge(h)); };
    for (const auto& edge : match.crowded)
      for (std::size_t i = 0; i < edge.size(); ++i)
        for (std::size_t j = i + 1; j < edge.size(); ++j)
          if (third(edge[i]) == third(edge[j])) mark(edge[i] / 3, edge[j] / 3);
    if (!drop.empty()) {
      Tally dup;
      std::size_t w = 0;
      for (std::size_t i = 0; i < tris.size(); ++i) {
        if (drop[i]) {
          dup.add(tri_origin[i]);
          continue;
        }
        tris[w] = tris[i];
        tri_origin[w] = tri_origin[i];
        ++w;
      }
      tris.resize(w);
      tri_origin.resize(w);
      report.add(MeshProblem::duplicate_face, ProblemAction::repaired, dup,
                 plural(dup.count, "face repeats", "faces repeat") + std::string(" the vertices of an earlier face"), "dropped");
      match = detail::match_edges(soup.n_vertices(), tris);
    }
  }

  // The soup had faces, but none is left.
  BuildResult refuse_no_face_left() {
    Tally t{1, {}};
    report.add(MeshProblem::empty_mesh, ProblemAction::refused, t, "", "");
    auto problems = report.take();
    for (auto& p : problems)
      if (p.kind == MeshProblem::empty_mesh) p.message = soup.source + ": the mesh is empty: no usable face is left";
    BuildResult result;
    result.problems = std::move(problems);
    return result;
  }

  // 5. Isolated vertices: compact the vertex list to the used ones.
  void drop_isolated_vertices() {
    std::vector<char> used(soup.n_vertices(), 0);
    for (const Tri& t : tris)
      for (auto v : t) used[static_cast<std::size_t>(v)] = 1;
    if (std::find(used.begin(), used.end(), 0) == used.end()) {
      vertex_origin.resize(soup.n_vertices());
      std::iota(vertex_origin.begin(), vertex_origin.end(), std::size_t{0});
    } else {
      std::vector<std::int32_t> new_index(soup.n_vertices(), -1);
      Tally isolated;
      for (std::size_t v = 0; v < soup.n_vertices(); ++v) {
        if (used[v]) {
          new_index[v] = static_cast<std::int32_t>(vertex_origin.size());
          vertex_origin.push_back(v);
        } else if (rep_of(static_cast<std::int64_t>(v)) == static_cast<std::int64_t>(v)) {
          isolated.add(v);
        }
      }
      for (Tri& t : tris)
        for (auto& v : t) v = new_index[static_cast<std::size_t>(v)];
      report.add(MeshProblem::isolated_vertex, ProblemAction::repaired, isolated,
                 plural(isolated.count, "vertex is", "vertices are") + std::string(" used by no face"), "dropped", true);
    }
    n_used_vertices = vertex_origin.size();
  }

  // Around one edge of 3+ faces, the faces that bound one solid wedge are paired again: sorted by
  // angle about the edge, a face whose halfedge runs against the edge's direction (smaller to
  // larger vertex) followed by one that runs along it enclose the wedge between them with both
  // normals pointing out of it, as two solids that touch along an edge do. Returns the pairs made.
  std::size_t pair_solid_wedges(const std::vector<std::int32_t>& edge) {
    auto at = [&](std::int32_t v) -> const Vec3& { return soup.positions[vertex_origin[static_cast<std::size_t>(v)]]; };
    const std::int32_t lo = std::min(detail::tail_vertex(tris, edge[0]), detail::head_vertex(tris, edge[0]));
    const std::int32_t hi = std::max(detail::tail_vertex(tris, edge[0]), detail::head_vertex(tris, edge[0]));
    const Vec3 d = (at(hi) - at(lo)).normalized();
    auto across = [&](std::int32_t h) {  // towards the face's third vertex, perpendicular to the edge
      const Vec3 u = at(detail::tail_vertex(tris, detail::prev_halfedge(h))) - at(lo);
      return Vec3(u - u.dot(d) * d);
    };
    const Vec3 e1 = across(edge[0]).normalized(), e2 = d.cross(e1);
    std::vector<std::pair<double, std::int32_t>> around;
    for (auto h : edge) {
      const Vec3 u = across(h);
      const double angle = std::atan2(u.dot(e2), u.dot(e1));
      around.emplace_back(std::isfinite(angle) ? angle : 0.0, h);  // a total order for the sort, whatever the input
    }
    std::sort(around.begin(), around.end());
    const std::size_t k = around.size();
    std::vector<char> taken(k, 0);
    std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
    for (std::size_t i = 0; i < k; ++i) {
      const std::size_t j = (i + 1) % k;
      const std::int32_t f = around[i].second, g = around[j].second;
      const bool f_against = detail::tail_vertex(tris, f) == hi, g_along = detail::tail_vertex(tris, g) == lo;
      if (taken[i] || taken[j] || !f_against || !g_along) continue;
      taken[i] = taken[j] = 1;
      pairs.emplace_back(f, g);
    }
    // All or none: a face left over beside paired ones would be a second edge between the same two
    // vertices.
    if (2 * pairs.size() != k) return 0;
    for (const auto& [f, g] : pairs) {
      match.partner[static_cast<std::size_t>(f)] = g;
      match.partner[static_cast<std::size_t>(g)] = f;
    }
    return pairs.size();
  }

  // After a cut and the vertex split: two boundary halfedges that run opposite ways between the
  // same two vertices lie on one sheet (each vertex is one fan of it, which has one boundary
  // halfedge out and one in), so the sheet meets itself along a cut edge: that edge is an ordinary
  // edge of the sheet again, closing the fans at both ends. Returns how many were joined.
  std::size_t rejoin_slits() {
    std::vector<std::pair<std::pair<std::int32_t, std::int32_t>, std::int32_t>> boundary;  // ((lo, hi), halfedge)
    for (std::size_t h = 0; h < opp.size(); ++h)
      if (opp[h] < 0) {
        const auto hi = static_cast<std::int32_t>(h);
        const std::int32_t a = detail::tail_vertex(tris, hi), b = detail::head_vertex(tris, hi);
        boundary.push_back({{std::min(a, b), std::max(a, b)}, hi});
      }
    std::sort(boundary.begin(), boundary.end());
    std::size_t joined = 0;
    for (std::size_t i = 0; i < boundary.size();) {
      std::size_t j = i;
      while (j < boundary.size() && boundary[j].first == boundary[i].first) ++j;
      if (j - i == 2) {
        const std::int32_t f = boundary[i].second, g = boundary[i + 1].second;
        if (detail::tail_vertex(tris, f) == detail::head_vertex(tris, g)) {
          opp[static_cast<std::size_t>(f)] = g;
          opp[static_cast<std::size_t>(g)] = f;
          ++joined;
        }
      }
      i = j;
    }
    return joined;
  }

  // 6. Edges with 3+ faces: refused (after the orientation has been checked too), or with repair
  //    cut: `match` pairs none of their halfedges; the faces that bound one solid wedge are paired
  //    again (pair_solid_wedges), every other face there keeps the edge as a boundary edge of its
  //    own. The orientation walk, which crosses paired edges only, then orients every sheet on its
  //    own, and the vertices the sheets share are split in step 8.
  void find_non_manifold_edges() {
    Tally non_manifold;
    if (!match.crowded.empty()) {
      std::vector<char> nm_face(tris.size(), 0);
      for (const auto& edge : match.crowded)
        for (auto h : edge) nm_face[static_cast<std::size_t>(h / 3)] = 1;
      for (std::size_t f = 0; f < tris.size(); ++f)
        if (nm_face[f]) non_manifold.add(tri_origin[f]);
    }
    if (non_manifold.count == 0) return;
    if (!options.cut_non_manifold_edges) {
      report.add(MeshProblem::non_manifold_edge, ProblemAction::refused, non_manifold,
                 plural(non_manifold.count, "face has", "faces have") + std::string(" an edge shared by 3 or more faces (non-manifold edge)"),
                 "use --repair to cut the surface along such edges into manifold sheets, each oriented on its own and fitted as a "
                 "shell of its own");
      return;
    }
    std::size_t paired = 0;
    for (const auto& edge : match.crowded) paired += pair_solid_wedges(edge);
    // Where: the first edges by their two ends (soup vertex indices, as in the file) and midpoint.
    std::ostringstream places;
    const std::size_t shown = std::min(match.crowded.size(), max_examples);
    for (std::size_t i = 0; i < shown; ++i) {
      const auto& edge = match.crowded[i];
      const auto h = edge.front();
      const auto a = vertex_origin[static_cast<std::size_t>(detail::tail_vertex(tris, h))];
      const auto b = vertex_origin[static_cast<std::size_t>(detail::head_vertex(tris, h))];
      const Vec3 mid = 0.5 * (soup.positions[a] + soup.positions[b]);
      places << (i ? ", " : "") << "edge " << std::min(a, b) << "-" << std::max(a, b) << " (" << edge.size() << " faces) at (" << mid.x()
             << ", " << mid.y() << ", " << mid.z() << ")";
    }
    if (match.crowded.size() > shown) places << ", ...";
    report.add(MeshProblem::non_manifold_edge, ProblemAction::repaired, non_manifold,
               plural(non_manifold.count, "face has", "faces have") + std::string(" an edge shared by 3 or more faces (") +
                   std::to_string(match.crowded.size()) + plural(match.crowded.size(), " non-manifold edge: ", " non-manifold edges: ") +
                   places.str() + ")",
               "cut along them into manifold sheets, each oriented on its own" +
                   (paired == 0 ? std::string()
                                : " (" + std::to_string(paired) + plural(paired, " pair", " pairs") +
                                      " of faces that enclose a solid wedge there kept together)"));
  }

  // 7. Orientation by a walk over manifold edges. The walk's components are the mesh's connected
  //    components once every vertex is one fan (step 8). Takes `match`'s partners as `opp`.
  bool orient_consistently() {
    face_component.assign(tris.size(), -1);
    const std::vector<std::int32_t>& partner = match.partner;

    // Walk: flip[f] says whether f must be reversed relative to the first face of its component.
    // With every edge's halfedges running opposite ways it only labels the components.
    std::vector<std::int32_t> stack;
    std::vector<char> conflict;
    std::vector<std::int8_t> flip;
    std::size_t flipped_total = 0;
    if (match.same_direction == 0) {
      for (std::size_t seed = 0; seed < tris.size(); ++seed) {
        if (face_component[seed] >= 0) continue;
        const auto c = static_cast<std::int32_t>(n_components++);
        face_component[seed] = c;
        stack.push_back(static_cast<std::int32_t>(seed));
        while (!stack.empty()) {
          const auto f = stack.back();
          stack.pop_back();
          for (int i = 0; i < 3; ++i) {
            const auto g = partner[static_cast<std::size_t>(3 * f + i)];
            if (g >= 0 && face_component[static_cast<std::size_t>(g / 3)] < 0) {
              face_component[static_cast<std::size_t>(g / 3)] = c;
              stack.push_back(g / 3);
            }
          }
        }
      }
    } else {
      flip.assign(tris.size(), -1);
      conflict.assign(tris.size(), 0);
      std::vector<std::int32_t> component;
      for (std::size_t seed = 0; seed < tris.size(); ++seed) {
        if (flip[seed] >= 0) continue;
        const auto c = static_cast<std::int32_t>(n_components++);
        component.clear();
        flip[seed] = 0;
        stack.push_back(static_cast<std::int32_t>(seed));
        while (!stack.empty()) {
          const auto f = stack.back();
          stack.pop_back();
          component.push_back(f);
          face_component[static_cast<std::size_t>(f)] = c;
          for (int i = 0; i < 3; ++i) {
            const auto h = 3 * f + i;
            const auto g = partner[static_cast<std::size_t>(h)];
            if (g < 0) continue;
            const auto f2 = g / 3;
            // Same direction along the edge means one of the two faces has to be reversed.
            const bool same_direction = detail::tail_vertex(tris, h) == detail::tail_vertex(tris, g);
            const std::int8_t want = static_cast<std::int8_t>(flip[static_cast<std::size_t>(f)] ^ (same_direction ? 1 : 0));
            if (flip[static_cast<std::size_t>(f2)] < 0) {
              flip[static_cast<std::size_t>(f2)] = want;
              stack.push_back(f2);
            } else if (flip[static_cast<std::size_t>(f2)] != want) {
              conflict[static_cast<std::size_t>(std::max(f, f2))] = 1;
            }
          }
        }
        // Keep the orientation most faces of the component already have.
        std::size_t n_flip = 0;
        for (auto f : component) n_flip += static_cast<std::size_t>(flip[static_cast<std::size_t>(f)]);
        if (2 * n_flip > component.size()) {
          for (auto f : component) flip[static_cast<std::size_t>(f)] ^= 1;
          n_flip = component.size() - n_flip;
        }
        flipped_total += n_flip;
      }
    }
    Tally conflicts;
    for (std::size_t f = 0; f < conflict.size(); ++f)
      if (conflict[f]) conflicts.add(tri_origin[f]);
    opp = std::move(match.partner);
    if (conflicts.count > 0) {
      report.add(MeshProblem::non_orientable, ProblemAction::refused, conflicts,
                 plural(conflicts.count, "face", "faces") +
                     std::string(" cannot be oriented consistently with their neighbours: the surface is not orientable"),
                 "");
    } else if (flipped_total > 0) {
      Tally t;
      std::vector<char> reverse(tris.size(), 0);
      for (std::size_t f = 0; f < tris.size(); ++f)
        if (flip[f]) {
          t.add(tri_origin[f]);
          reverse[f] = 1;
        }
      report.add(MeshProblem::inconsistent_orientation, ProblemAction::repaired, t,
                 plural(t.count, "face was", "faces were") + std::string(" oriented against their neighbours"), "reversed");
      reverse_triangles(tris, opp, reverse);
    }
    return !report.refused();
  }

  // 8. Pinched vertices: the faces around a vertex must form one fan.
  bool split_pinched_vertices() {
    starts = detail::vertex_starts(n_used_vertices, tris, opp);
    const std::vector<std::int32_t> bad = detail::bad_vertices(starts, opp);
    Tally pinched;
    for (auto v : bad) pinched.add(vertex_origin[static_cast<std::size_t>(v)]);
    const bool split = options.split_non_manifold_vertices || options.cut_non_manifold_edges;
    if (!bad.empty() && split) {
      // Every fan after the first gets a copy of the vertex: fans that start at a boundary
      // halfedge first, then closed ones.
      const auto out = detail::outgoing_halfedges(n_used_vertices, tris);
      std::vector<char> visited(opp.size(), 0);
      std::vector<std::pair<std::int32_t, std::size_t>> splits;  // (halfedge, new vertex slot)
      for (auto vi : bad) {
        const auto v = static_cast<std::size_t>(vi);
        const auto begin = static_cast<std::size_t>(out.offsets[v]), end = static_cast<std::size_t>(out.offsets[v + 1]);
        int fans = 0;
        splits.clear();
        for (int pass = 0; pass < 2; ++pass)
          for (std::size_t k = begin; k < end; ++k) {
            const auto start = out.halfedges[k];
            if (visited[static_cast<std::size_t>(start)] || (pass == 0 && opp[static_cast<std::size_t>(start)] >= 0)) continue;
            ++fans;
            auto h = start;
            while (h >= 0 && !visited[static_cast<std::size_t>(h)]) {
              visited[static_cast<std::size_t>(h)] = 1;
              if (fans > 1) splits.emplace_back(h, static_cast<std::size_t>(fans - 2));
              h = opp[static_cast<std::size_t>(detail::prev_halfedge(h))];
            }
          }
        std::vector<std::int32_t> copies(static_cast<std::size_t>(fans - 1));
        for (auto& c : copies) {
          c = static_cast<std::int32_t>(vertex_origin.size());
          vertex_origin.push_back(vertex_origin[v]);
        }
        for (const auto& [h, slot] : splits) tris[static_cast<std::size_t>(h / 3)][static_cast<std::size_t>(h % 3)] = copies[slot];
      }
      starts = detail::vertex_starts(vertex_origin.size(), tris, opp);
    }
    if (options.cut_non_manifold_edges && !match.crowded.empty()) {
      const std::size_t joined = rejoin_slits();
      if (joined > 0) {
        report.append(MeshProblem::non_manifold_edge, "; " + std::to_string(joined) + plural(joined, " cut edge was", " cut edges were") +
                                                          " joined again where a sheet meets itself");
        starts = detail::vertex_starts(vertex_origin.size(), tris, opp);
      }
    }
    if (split)
      report.add(MeshProblem::non_manifold_vertex, ProblemAction::repaired, pinched,
                 plural(pinched.count, "vertex is", "vertices are") + std::string(" non-manifold (faces around it form several fans)"),
                 "split into one vertex per fan", true);
    else
      report.add(MeshProblem::non_manifold_vertex, ProblemAction::refused, pinched,
                 plural(pinched.count, "vertex is", "vertices are") +
                     std::string(" non-manifold (faces around it form several fans, like two cones touching at the tip)"),
                 "use --repair to split such vertices", true);
    return !report.refused();
  }

  // 9. Components; closed ones are turned outward. `positions` are the mesh vertices' positions.
  void orient_closed_outward(const std::vector<Vec3>& positions) {
    if (n_components > 1) {
      Tally t;
      t.count = n_components;
      report.add(MeshProblem::several_components, ProblemAction::noted, t, "connected components", "each is handled on its own");
    }
    if (options.orient_closed_outward) {
      // A component is closed when every halfedge has an opposite.
      std::vector<char> open(n_components, 0);
      for (std::size_t hs = 0; hs < opp.size(); ++hs)
        if (opp[hs] < 0) open[static_cast<std::size_t>(face_component[hs / 3])] = 1;
      if (std::find(open.begin(), open.end(), 0) != open.end()) {
        std::vector<double> volume(n_components, 0.0);
        std::vector<Vec3> origin(n_components, Vec3::Zero());
        for (std::size_t f = 0; f < tris.size(); ++f) origin[static_cast<std::size_t>(face_component[f])] = positions[static_cast<std::size_t>(tris[f][0])];
        for (std::size_t f = 0; f < tris.size(); ++f) {
          const auto c = static_cast<std::size_t>(face_component[f]);
          if (open[c]) continue;
          const Vec3& o = origin[c];
          const Vec3 a = positions[static_cast<std::size_t>(tris[f][0])] - o;
          const Vec3 b = positions[static_cast<std::size_t>(tris[f][1])] - o;
          const Vec3 d = positions[static_cast<std::size_t>(tris[f][2])] - o;
          volume[c] += a.dot(b.cross(d));
        }
        Tally inward;
        std::vector<char> turn(n_components, 0);
        for (std::size_t c = 0; c < n_components; ++c) turn[c] = !open[c] && volume[c] < 0;
        inward.count = static_cast<std::size_t>(std::count(turn.begin(), turn.end(), 1));
        if (inward.count > 0) {
          std::vector<char> reverse(tris.size(), 0);
          for (std::size_t f = 0; f < tris.size(); ++f)
            if (turn[static_cast<std::size_t>(face_component[f])]) {
              if (inward.first.size() < max_examples && (inward.first.empty() || face_component[f] != face_component[f - 1]))
                inward.first.push_back(tri_origin[f]);
              reverse[f] = 1;
            }
          reverse_triangles(tris, opp, reverse);
          starts = detail::vertex_starts(vertex_origin.size(), tris, opp);
        }
        report.add(MeshProblem::inward_orientation, ProblemAction::repaired, inward,
                   plural(inward.count, "closed component has", "closed components have") +
                       std::string(" normals pointing inward (first face of each listed)"),
                   "all its faces were reversed");
      }
    }
  }

  // The mesh vertices' positions; with `take` (the soup's own positions) they are moved instead of
  // copied when every soup vertex is kept as it is.
  std::vector<Vec3> kept_positions(std::vector<Vec3>* take) {
    std::vector<Vec3> positions;
    if (vertex_origin.size() == soup.n_vertices() && n_used_vertices == soup.n_vertices()) {
      // vertex_origin is the identity
      if (take) positions = std::move(*take);
      else positions = soup.positions;
    } else {
      positions.resize(vertex_origin.size());
      for (std::size_t v = 0; v < vertex_origin.size(); ++v) positions[v] = soup.positions[vertex_origin[v]];
    }
    return positions;
  }

  BuildResult assemble(std::vector<Vec3> positions) {
    BuildResult result;
    std::vector<std::int32_t> vertex_halfedge(starts.size());
    for (std::size_t v = 0; v < starts.size(); ++v) vertex_halfedge[v] = starts[v].start;
    result.mesh = detail::assemble_surface_mesh(std::move(positions), std::move(tris), std::move(opp), std::move(vertex_halfedge));
    result.face_origin = std::move(tri_origin);
    result.vertex_origin = std::move(vertex_origin);
    result.problems = report.take();
    return result;
  }
};

BuildResult build(const PolygonSoup& soup, const BuildOptions& options, std::vector<Vec3>* take_positions) {
  MeshBuild b(soup, options);
  if (b.n_soup_faces == 0) return b.refuse_empty_soup();
  if (!b.check_indices_and_coordinates()) return b.refused();
  b.merge_coincident_vertices();
  b.triangulate_faces();
  b.drop_duplicate_faces();
  if (b.tris.empty()) return b.refuse_no_face_left();
  b.drop_isolated_vertices();
  b.find_non_manifold_edges();
  if (!b.orient_consistently()) return b.refused();
  if (!b.split_pinched_vertices()) return b.refused();
  std::vector<Vec3> positions = b.kept_positions(take_positions);
  b.orient_closed_outward(positions);
  return b.assemble(std::move(positions));
}

}  // namespace

BuildResult build_mesh(const PolygonSoup& soup, const BuildOptions& options) { return build(soup, options, nullptr); }

BuildResult build_mesh(PolygonSoup&& soup, const BuildOptions& options) { return build(soup, options, &soup.positions); }

BuildResult build_mesh_or_throw(const PolygonSoup& soup, const BuildOptions& options) {
  BuildResult r = build_mesh(soup, options);
  throw_if_unusable(r);
  return r;
}

BuildResult build_mesh_or_throw(PolygonSoup&& soup, const BuildOptions& options) {
  BuildResult r = build_mesh(std::move(soup), options);
  throw_if_unusable(r);
  return r;
}

void throw_if_unusable(const BuildResult& r) {
  if (r.usable()) return;
  const bool topological = std::any_of(r.problems.begin(), r.problems.end(), [](const ProblemReport& p) {
    return p.action == ProblemAction::refused &&
           (p.kind == MeshProblem::non_manifold_edge || p.kind == MeshProblem::non_manifold_vertex ||
            p.kind == MeshProblem::non_orientable);
  });
  if (topological) throw TopologyError(r.refusal());
  throw InvalidInputError(r.refusal());
}

}  // namespace meshfit
