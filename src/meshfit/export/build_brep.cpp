#include "meshfit/export/build_brep.h"

#include <sstream>

#include <BRep_Builder.hxx>
#include <Geom2d_Line.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Precision.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>

#include "meshfit/core/error.h"
#include "meshfit/core/union_find.h"
#include "meshfit/export/detail/occt_shape.h"

namespace meshfit {
namespace {

gp_Pnt point(const Vec3& p) { return gp_Pnt(p.x(), p.y(), p.z()); }

//! Distinct knots and their multiplicities (exact comparison: clamped knot vectors repeat values).
void compress_knots(const std::vector<double>& knots, TColStd_Array1OfReal& values, TColStd_Array1OfInteger& mults) {
  std::vector<double> v;
  std::vector<int> m;
  for (const double k : knots) {
    if (!v.empty() && v.back() == k) {
      ++m.back();
    } else {
      v.push_back(k);
      m.push_back(1);
    }
  }
  values.Resize(1, static_cast<int>(v.size()), Standard_False);
  mults.Resize(1, static_cast<int>(m.size()), Standard_False);
  for (std::size_t i = 0; i < v.size(); ++i) {
    values(static_cast<int>(i) + 1) = v[i];
    mults(static_cast<int>(i) + 1) = m[i];
  }
}

Handle(Geom_BSplineCurve) occt_curve(const BSplineCurve& c) {
  TColgp_Array1OfPnt poles(1, c.n_control_points());
  for (int i = 0; i < c.n_control_points(); ++i) poles(i + 1) = point(c.control_points()[static_cast<std::size_t>(i)]);
  TColStd_Array1OfReal knots(1, 1);
  TColStd_Array1OfInteger mults(1, 1);
  compress_knots(c.knots(), knots, mults);
  return new Geom_BSplineCurve(poles, knots, mults, c.degree());
}

Handle(Geom_BSplineSurface) occt_surface(const BSplineSurface& s) {
  TColgp_Array2OfPnt poles(1, s.n_u(), 1, s.n_v());
  for (int i = 0; i < s.n_u(); ++i)
    for (int j = 0; j < s.n_v(); ++j) poles(i + 1, j + 1) = point(s.control_point(i, j));
  TColStd_Array1OfReal ku(1, 1), kv(1, 1);
  TColStd_Array1OfInteger mu(1, 1), mv(1, 1);
  compress_knots(s.knots_u(), ku, mu);
  compress_knots(s.knots_v(), kv, mv);
  return new Geom_BSplineSurface(poles, ku, kv, mu, mv, s.degree_u(), s.degree_v());
}

//! Side k of the unit square as a line in the curve's parameter t in [0, 1] (fit_input.h): the side
//! is walked by s = t when forward, s = 1 - t when backward.
Handle(Geom2d_Line) side_line(int k, bool forward) {
  static const double start[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  static const double dir[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  const double* a = start[k];
  const double* d = dir[k];
  if (forward) return new Geom2d_Line(gp_Pnt2d(a[0], a[1]), gp_Dir2d(d[0], d[1]));
  return new Geom2d_Line(gp_Pnt2d(a[0] + d[0], a[1] + d[1]), gp_Dir2d(-d[0], -d[1]));
}

[[noreturn]] void fail(const std::string& msg) { throw InvalidInputError("B-rep: " + msg); }

//! Signed volume enclosed by the control nets of `patches` (each cell split into two triangles):
//! positive when their normals point outward. The nets close up because neighbours share their
//! boundary control points.
double control_net_volume(const PatchNetwork& network, const std::vector<std::size_t>& patches) {
  double six_v = 0;
  for (const std::size_t p : patches) {
    const BSplineSurface& s = network.patches[p];
    for (int i = 0; i + 1 < s.n_u(); ++i)
      for (int j = 0; j + 1 < s.n_v(); ++j) {
        const Vec3& a = s.control_point(i, j);
        const Vec3& b = s.control_point(i + 1, j);
        const Vec3& c = s.control_point(i + 1, j + 1);
        const Vec3& d = s.control_point(i, j + 1);
        six_v += a.dot(b.cross(c)) + a.dot(c.cross(d));
      }
  }
  return six_v / 6.0;
}

}  // namespace

BrepShape build_brep(const PatchNetwork& network, const PatchSides& sides) {
  detail::silence_occt();
  const std::size_t n_patches = network.patches.size();
  if (sides.size() != n_patches) {
    std::ostringstream m;
    m << sides.size() << " patch side lists for " << n_patches << " patches";
    fail(m.str());
  }
  if (n_patches == 0) fail("no patches");
  const std::size_t n_curves = network.map.curve.size();
  std::vector<int> uses(n_curves, 0);
  for (std::size_t p = 0; p < n_patches; ++p)
    for (int k = 0; k < 4; ++k) {
      const PatchSide& s = sides[p][static_cast<std::size_t>(k)];
      if (!s.curve.valid() || s.curve.index() >= n_curves || network.map.curve[s.curve.index()].empty()) {
        std::ostringstream m;
        m << "patch " << p << " side " << k << ": curve " << s.curve.value() << " has no control points";
        fail(m.str());
      }
      if (++uses[s.curve.index()] > 2) {
        std::ostringstream m;
        m << "curve " << s.curve.value() << " is a side of more than two patches";
        fail(m.str());
      }
    }

  const double tol = Precision::Confusion();
  BRep_Builder builder;

  // Vertices: one per corner unknown.
  std::vector<TopoDS_Vertex> corner(network.unknowns.size());
  auto vertex = [&](std::int32_t unknown) -> const TopoDS_Vertex& {
    TopoDS_Vertex& v = corner[static_cast<std::size_t>(unknown)];
    if (v.IsNull()) builder.MakeVertex(v, point(network.unknowns[static_cast<std::size_t>(unknown)]), tol);
    return v;
  };
  // Edges: one per used curve, on [0, 1].
  std::vector<TopoDS_Edge> edges(n_curves);
  for (std::size_t c = 0; c < n_curves; ++c) {
    if (uses[c] == 0) continue;
    const BSplineCurve curve = network.curve(c);
    TopoDS_Edge& e = edges[c];
    builder.MakeEdge(e, occt_curve(curve), tol);
    builder.Add(e, vertex(network.map.curve[c].front()).Oriented(TopAbs_FORWARD));
    builder.Add(e, vertex(network.map.curve[c].back()).Oriented(TopAbs_REVERSED));
    builder.Range(e, curve.u_min(), curve.u_max());
  }
  // Faces.
  std::vector<TopoDS_Face> faces(n_patches);
  for (std::size_t p = 0; p < n_patches; ++p) {
    TopoDS_Face& f = faces[p];
    builder.MakeFace(f, occt_surface(network.patches[p]), tol);
    TopoDS_Wire w;
    builder.MakeWire(w);
    for (int k = 0; k < 4; ++k) {
      const PatchSide& s = sides[p][static_cast<std::size_t>(k)];
      const TopoDS_Edge& e = edges[s.curve.index()];
      int other = -1;  // the other side of this patch on the same curve (a seam)
      for (int l = 0; l < 4; ++l)
        if (l != k && sides[p][static_cast<std::size_t>(l)].curve == s.curve) other = l;
      if (other < 0) {
        builder.UpdateEdge(e, side_line(k, s.forward), f, tol);
      } else if (k < other) {
        // A closed edge of the face: its first pcurve is for the forward occurrence in the wire.
        const PatchSide& t = sides[p][static_cast<std::size_t>(other)];
        if (s.forward == t.forward) {
          std::ostringstream m;
          m << "patch " << p << ": sides " << k << " and " << other << " run along curve " << s.curve.value()
            << " in the same direction";
          fail(m.str());
        }
        const int fwd = s.forward ? k : other, bwd = s.forward ? other : k;
        builder.UpdateEdge(e, side_line(fwd, true), side_line(bwd, false), f, tol);
      }
      builder.Add(w, s.forward ? e : TopoDS::Edge(e.Reversed()));
    }
    w.Closed(Standard_True);
    builder.Add(f, w);
  }

  // Components: patches joined by shared curves.
  UnionFind components(n_patches);
  std::vector<std::int32_t> first_patch(n_curves, -1);
  for (std::size_t p = 0; p < n_patches; ++p)
    for (const PatchSide& s : sides[p]) {
      std::int32_t& q = first_patch[s.curve.index()];
      if (q < 0) q = static_cast<std::int32_t>(p);
      else components.unite(q, static_cast<std::int32_t>(p));
    }
  std::vector<std::vector<std::size_t>> members(n_patches);
  for (std::size_t p = 0; p < n_patches; ++p) members[static_cast<std::size_t>(components.find(static_cast<std::int32_t>(p)))].push_back(p);

  std::vector<TopoDS_Shape> solids, shells;
  for (const auto& patches : members) {
    if (patches.empty()) continue;
    TopoDS_Shell shell;
    builder.MakeShell(shell);
    bool closed = true;
    for (const std::size_t p : patches) {
      builder.Add(shell, faces[p]);
      for (const PatchSide& s : sides[p]) closed = closed && uses[s.curve.index()] == 2;
    }
    shell.Closed(closed);
    if (!closed) {
      shells.push_back(shell);
      continue;
    }
    if (control_net_volume(network, patches) < 0) shell.Reverse();
    TopoDS_Solid solid;
    builder.MakeSolid(solid);
    builder.Add(solid, shell);
    solids.push_back(solid);
  }
  if (solids.size() + shells.size() == 1) return detail::wrap_shape(solids.empty() ? shells.front() : solids.front());
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  for (const TopoDS_Shape& s : solids) builder.Add(compound, s);
  for (const TopoDS_Shape& s : shells) builder.Add(compound, s);
  return detail::wrap_shape(compound);
}

}  // namespace meshfit
