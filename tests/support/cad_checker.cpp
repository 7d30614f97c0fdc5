#include "support/cad_checker.h"

#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom_Surface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Reader.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <STEPControl_Reader.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "meshfit/mesh/load_mesh.h"

namespace meshfit::test {
namespace {

using P3 = std::array<double, 3>;

P3 sub(const P3& a, const P3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
P3 add_scaled(const P3& a, const P3& d, double t) { return {a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]}; }
double dot(const P3& a, const P3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double dist2(const P3& a, const P3& b) { return dot(sub(a, b), sub(a, b)); }

//! The closest point of triangle abc to p and its barycentric weights (Ericson, Real-Time
//! Collision Detection, 5.1.5).
struct TrianglePoint {
  P3 point;
  std::array<double, 3> weights;
};

TrianglePoint closest_on_triangle(const P3& p, const P3& a, const P3& b, const P3& c) {
  const P3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {a, {1, 0, 0}};
  const P3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {b, {0, 1, 0}};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {add_scaled(a, ab, v), {1 - v, v, 0}};
  }
  const P3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {c, {0, 0, 1}};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {add_scaled(a, ac, w), {1 - w, 0, w}};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {add_scaled(b, sub(c, b), w), {0, 1 - w, w}};
  }
  const double denom = 1 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {add_scaled(add_scaled(a, ab, v), ac, w), {1 - v - w, v, w}};
}

//! Nearest-triangle queries over a fixed triangle set: a median-split tree of axis-aligned boxes.
class TriangleTree {
 public:
  TriangleTree(const std::vector<P3>& points, const std::vector<std::array<int, 3>>& triangles) : points_(points), triangles_(triangles) {
    std::vector<int> order(triangles.size());
    std::iota(order.begin(), order.end(), 0);
    centroids_.resize(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t)
      for (int k = 0; k < 3; ++k)
        centroids_[t][static_cast<std::size_t>(k)] =
            (points[triangles[t][0]][k] + points[triangles[t][1]][k] + points[triangles[t][2]][k]) / 3;
    if (!order.empty()) build(order, 0, order.size());
    order_ = std::move(order);
  }

  struct Hit {
    int triangle = -1;
    double distance2 = std::numeric_limits<double>::infinity();
    TrianglePoint at;
  };

  Hit nearest(const P3& p) const {
    Hit hit;
    if (!nodes_.empty()) visit(0, p, hit);
    return hit;
  }

 private:
  struct Node {
    P3 lo, hi;
    std::size_t begin = 0, end = 0;  //!< leaf: order_[begin, end)
    int left = -1, right = -1;
  };

  int build(std::vector<int>& order, std::size_t begin, std::size_t end) {
    Node node;
    node.lo = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    node.hi = {-node.lo[0], -node.lo[1], -node.lo[2]};
    for (std::size_t i = begin; i < end; ++i)
      for (const int v : triangles_[static_cast<std::size_t>(order[i])])
        for (std::size_t k = 0; k < 3; ++k) {
          node.lo[k] = std::min(node.lo[k], points_[static_cast<std::size_t>(v)][k]);
          node.hi[k] = std::max(node.hi[k], points_[static_cast<std::size_t>(v)][k]);
        }
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(node);
    if (end - begin <= 4) {
      nodes_[static_cast<std::size_t>(id)].begin = begin;
      nodes_[static_cast<std::size_t>(id)].end = end;
      return id;
    }
    std::size_t axis = 0;
    for (std::size_t k = 1; k < 3; ++k)
      if (node.hi[k] - node.lo[k] > node.hi[axis] - node.lo[axis]) axis = k;
    const std::size_t mid = (begin + end) / 2;
    std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(begin), order.begin() + static_cast<std::ptrdiff_t>(mid),
                     order.begin() + static_cast<std::ptrdiff_t>(end),
                     [&](int a, int b) { return centroids_[static_cast<std::size_t>(a)][axis] < centroids_[static_cast<std::size_t>(b)][axis]; });
    const int left = build(order, begin, mid);
    const int right = build(order, mid, end);
    nodes_[static_cast<std::size_t>(id)].left = left;
    nodes_[static_cast<std::size_t>(id)].right = right;
    return id;
  }

  static double box_distance2(const Node& n, const P3& p) {
    double d = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double e = std::max({n.lo[k] - p[k], 0.0, p[k] - n.hi[k]});
      d += e * e;
    }
    return d;
  }

  void visit(int id, const P3& p, Hit& hit) const {
    const Node& n = nodes_[static_cast<std::size_t>(id)];
    if (box_distance2(n, p) >= hit.distance2) return;
    if (n.left < 0) {
      for (std::size_t i = n.begin; i < n.end; ++i) {
        const auto& t = triangles_[static_cast<std::size_t>(order_[i])];
        const TrianglePoint q = closest_on_triangle(p, points_[static_cast<std::size_t>(t[0])], points_[static_cast<std::size_t>(t[1])],
                                                    points_[static_cast<std::size_t>(t[2])]);
        const double d = dist2(p, q.point);
        if (d < hit.distance2) hit = {order_[i], d, q};
      }
      return;
    }
    const double dl = box_distance2(nodes_[static_cast<std::size_t>(n.left)], p);
    const double dr = box_distance2(nodes_[static_cast<std::size_t>(n.right)], p);
    if (dl <= dr) {
      visit(n.left, p, hit);
      visit(n.right, p, hit);
    } else {
      visit(n.right, p, hit);
      visit(n.left, p, hit);
    }
  }

  const std::vector<P3>& points_;
  const std::vector<std::array<int, 3>>& triangles_;
  std::vector<P3> centroids_;
  std::vector<Node> nodes_;
  std::vector<int> order_;
};

P3 to_p3(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }

struct FaceData {
  TopoDS_Face face;
  Handle(Geom_Surface) surface;
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
};

TopoDS_Shape read_shape(const std::filesystem::path& file) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { Message::DefaultMessenger()->ChangePrinters().Clear(); });
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::unique_ptr<XSControl_Reader> reader;
  if (ext == ".step" || ext == ".stp") reader = std::make_unique<STEPControl_Reader>();
  else if (ext == ".iges" || ext == ".igs") reader = std::make_unique<IGESControl_Reader>();
  else throw std::invalid_argument("check_cad_file: not a STEP or IGES file: " + file.string());
  if (reader->ReadFile(file.string().c_str()) != IFSelect_RetDone) return {};
  reader->TransferRoots();
  return reader->OneShape();
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size()))) - (q > 0 ? 1 : 0);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

//! The unit normal of the face at (u, v), turned with the face's orientation; false where undefined.
bool face_normal(const FaceData& f, double u, double v, gp_Dir& normal) {
  GeomLProp_SLProps props(f.surface, u, v, 1, 1e-12);
  if (!props.IsNormalDefined()) return false;
  normal = props.Normal();
  if (f.face.Orientation() == TopAbs_REVERSED) normal.Reverse();
  return true;
}

}  // namespace

double CheckMesh::diagonal() const {
  if (points.empty()) return 0;
  P3 lo = points[0], hi = points[0];
  for (const P3& p : points)
    for (std::size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  return std::sqrt(dist2(lo, hi));
}

CheckMesh check_mesh_from_file(const std::filesystem::path& path) { return check_mesh(load_mesh_or_throw(path.string()).build.mesh); }

CheckMesh check_mesh(const SurfaceMesh& m) {
  CheckMesh mesh;
  for (const Vec3& x : m.positions()) mesh.points.push_back({x.x(), x.y(), x.z()});
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    const auto vs = m.vertices(Face(static_cast<std::int32_t>(f)));
    mesh.triangles.push_back({vs[0].value(), vs[1].value(), vs[2].value()});
  }
  return mesh;
}

std::string CadCheck::summary() const {
  std::ostringstream s;
  s << "read " << read << ", valid " << valid << ", faces " << faces << ", shells " << shells << " (" << closed_shells << " closed), solids "
    << solids << ", free edges after sewing " << free_edges << "; mesh->surface max " << mesh_to_surface_max << " rms " << mesh_to_surface_rms
    << "; surface->mesh max " << surface_to_mesh_max << " rms " << surface_to_mesh_rms << " (of the diagonal); seams: " << seam_samples
    << " samples, gap max " << seam_gap_max << ", angle median " << seam_angle_median << " p95 " << seam_angle_p95 << " max " << seam_angle_max
    << " degrees";
  return s.str();
}

CadCheck check_cad_file(const std::filesystem::path& cad_file, const CheckMesh& mesh, const CadCheckOptions& options) {
  CadCheck r;
  const double diagonal = mesh.diagonal();
  const TopoDS_Shape shape = read_shape(cad_file);
  if (shape.IsNull()) return r;
  r.read = true;
  r.valid = BRepCheck_Analyzer(shape).IsValid();
  std::vector<FaceData> faces;
  for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) {
    FaceData f;
    f.face = TopoDS::Face(e.Current());
    f.surface = BRep_Tool::Surface(f.face);
    BRepTools::UVBounds(f.face, f.u0, f.u1, f.v0, f.v1);
    faces.push_back(f);
  }
  r.faces = faces.size();
  for (TopExp_Explorer e(shape, TopAbs_SHELL); e.More(); e.Next()) {
    ++r.shells;
    if (BRep_Tool::IsClosed(e.Current())) ++r.closed_shells;
  }
  for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) ++r.solids;
  if (faces.empty() || mesh.triangles.empty()) return r;

  // Free edges after sewing the faces anew: what a CAD system's sewing would leave open.
  BRepBuilderAPI_Sewing sewing(options.sewing_tolerance * diagonal);
  for (const FaceData& f : faces) sewing.Add(f.face);
  sewing.Perform();
  r.free_edges = static_cast<std::size_t>(sewing.NbFreeEdges());

  // Surface -> mesh: a grid of samples on every face to the nearest mesh triangle. The samples are
  // also the tessellation that seeds mesh -> surface.
  const int n = std::max(options.face_samples, 2);
  const TriangleTree mesh_tree(mesh.points, mesh.triangles);
  std::vector<P3> samples;
  std::vector<std::array<double, 2>> sample_uv;
  std::vector<std::size_t> sample_face;
  double sum2 = 0, max2 = 0;
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const FaceData& f = faces[fi];
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double u = f.u0 + (f.u1 - f.u0) * i / (n - 1), v = f.v0 + (f.v1 - f.v0) * j / (n - 1);
        const P3 p = to_p3(f.surface->Value(u, v));
        const double d2 = mesh_tree.nearest(p).distance2;
        sum2 += d2;
        max2 = std::max(max2, d2);
        samples.push_back(p);
        sample_uv.push_back({u, v});
        sample_face.push_back(fi);
      }
  }
  r.surface_to_mesh_max = std::sqrt(max2) / diagonal;
  r.surface_to_mesh_rms = std::sqrt(sum2 / static_cast<double>(samples.size())) / diagonal;

  // Mesh -> surface: per vertex, the nearest triangle of the faces' sample grids gives a face and a
  // start (u, v); OpenCASCADE's projection onto that face's surface from there gives the distance
  // (never more than the distance to the grid's nearest sample, which lies on the surface too).
  std::vector<std::array<int, 3>> grid;
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const int base = static_cast<int>(fi) * n * n;
    for (int i = 0; i + 1 < n; ++i)
      for (int j = 0; j + 1 < n; ++j) {
        const int a = base + i * n + j, b = a + n, c = a + n + 1, d = a + 1;
        grid.push_back({a, b, c});
        grid.push_back({a, c, d});
      }
  }
  const TriangleTree grid_tree(samples, grid);
  std::vector<Handle(ShapeAnalysis_Surface)> analysers(faces.size());
  sum2 = max2 = 0;
  for (const P3& x : mesh.points) {
    const TriangleTree::Hit hit = grid_tree.nearest(x);
    const auto& t = grid[static_cast<std::size_t>(hit.triangle)];
    const std::size_t fi = sample_face[static_cast<std::size_t>(t[0])];
    double u = 0, v = 0, nearest_sample2 = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < 3; ++k) {
      const auto s = static_cast<std::size_t>(t[k]);
      u += hit.at.weights[k] * sample_uv[s][0];
      v += hit.at.weights[k] * sample_uv[s][1];
      nearest_sample2 = std::min(nearest_sample2, dist2(x, samples[s]));
    }
    const FaceData& f = faces[fi];
    if (analysers[fi].IsNull()) analysers[fi] = new ShapeAnalysis_Surface(f.surface);
    const gp_Pnt p(x[0], x[1], x[2]);
    gp_Pnt2d uv = analysers[fi]->NextValueOfUV(gp_Pnt2d(u, v), p, 1e-12 * diagonal);
    const double uc = std::clamp(uv.X(), f.u0, f.u1), vc = std::clamp(uv.Y(), f.v0, f.v1);
    double d2 = std::min(nearest_sample2, p.SquareDistance(f.surface->Value(uc, vc)));
    // A local projection can stop in another basin (folded or strongly curved patches): where it
    // ends clearly farther than the tessellation, OpenCASCADE's global projection onto the face.
    if (d2 > 1.0001 * hit.distance2 + 1e-24 * diagonal * diagonal) {
      GeomAPI_ProjectPointOnSurf global(p, f.surface, f.u0, f.u1, f.v0, f.v1);
      if (global.NbPoints() > 0) d2 = std::min(d2, global.LowerDistance() * global.LowerDistance());
    }
    sum2 += d2;
    max2 = std::max(max2, d2);
  }
  r.mesh_to_surface_max = std::sqrt(max2) / diagonal;
  r.mesh_to_surface_rms = std::sqrt(sum2 / static_cast<double>(mesh.points.size())) / diagonal;

  // Seams: every edge with two faces, sampled along its p-curves on both; on the shape as read
  // when its faces share edges (a STEP shell), else on the sewn faces (IGES's separate faces).
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  bool shared = false;
  for (int i = 1; i <= edge_faces.Extent() && !shared; ++i) shared = edge_faces.FindFromIndex(i).Extent() > 1;
  if (!shared) {
    edge_faces.Clear();
    TopExp::MapShapesAndAncestors(sewing.SewedShape(), TopAbs_EDGE, TopAbs_FACE, edge_faces);
  }
  std::vector<double> angles;
  for (int i = 1; i <= edge_faces.Extent(); ++i) {
    const TopoDS_Edge edge = TopoDS::Edge(edge_faces.FindKey(i));
    if (BRep_Tool::Degenerated(edge)) continue;
    std::vector<TopoDS_Face> adjacent;
    for (const TopoDS_Shape& s : edge_faces.FindFromIndex(i)) {
      const TopoDS_Face f = TopoDS::Face(s);
      if (std::none_of(adjacent.begin(), adjacent.end(), [&](const TopoDS_Face& g) { return g.IsSame(f); })) adjacent.push_back(f);
    }
    if (adjacent.size() != 2) continue;
    FaceData side[2];
    Handle(Geom2d_Curve) pcurve[2];
    double first[2], last[2];
    for (int k = 0; k < 2; ++k) {
      side[k].face = adjacent[static_cast<std::size_t>(k)];
      side[k].surface = BRep_Tool::Surface(side[k].face);
      pcurve[k] = BRep_Tool::CurveOnSurface(edge, side[k].face, first[k], last[k]);
    }
    if (pcurve[0].IsNull() || pcurve[1].IsNull()) continue;
    const int m = std::max(options.edge_samples, 2);
    for (int s = 0; s < m; ++s) {
      const double t = static_cast<double>(s) / (m - 1);
      gp_Pnt point[2];
      gp_Dir normal[2];
      bool defined = true;
      for (int k = 0; k < 2; ++k) {
        const gp_Pnt2d uv = pcurve[k]->Value(first[k] + t * (last[k] - first[k]));
        point[k] = side[k].surface->Value(uv.X(), uv.Y());
        defined = face_normal(side[k], uv.X(), uv.Y(), normal[k]) && defined;
      }
      r.seam_gap_max = std::max(r.seam_gap_max, point[0].Distance(point[1]) / diagonal);
      ++r.seam_samples;
      if (defined) angles.push_back(normal[0].Angle(normal[1]) * 180 / M_PI);
    }
  }
  r.seam_angle_median = percentile(angles, 0.5);
  r.seam_angle_p95 = percentile(angles, 0.95);
  r.seam_angle_max = angles.empty() ? 0 : *std::max_element(angles.begin(), angles.end());
  return r;
}

}  // namespace meshfit::test
