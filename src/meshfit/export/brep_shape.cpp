#include "meshfit/export/brep_shape.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include <BRepCheck.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepCheck_ListOfStatus.hxx>
#include <BRepCheck_Result.hxx>
#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <BSplCLib.hxx>
#include <GProp_GProps.hxx>
#include <Geom2d_Line.hxx>
#include <Geom_BSplineSurface.hxx>
#include <ShapeAnalysis_FreeBounds.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Iterator.hxx>
#include <math.hxx>
#include <math_Matrix.hxx>
#include <math_Vector.hxx>
#include <TopoDS_Compound.hxx>

#include "meshfit/export/detail/occt_shape.h"

namespace meshfit {
namespace {

std::size_t count(const TopoDS_Shape& shape, TopAbs_ShapeEnum type) {
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(shape, type, map);
  return static_cast<std::size_t>(map.Extent());
}

const char* type_name(TopAbs_ShapeEnum type) {
  switch (type) {
    case TopAbs_VERTEX: return "vertex";
    case TopAbs_EDGE: return "edge";
    case TopAbs_WIRE: return "wire";
    case TopAbs_FACE: return "face";
    case TopAbs_SHELL: return "shell";
    case TopAbs_SOLID: return "solid";
    default: return "shape";
  }
}

//! The analyzer's statuses on the sub-shapes, "face 3: <status>", at most `limit` of them.
std::string check_problems(const BRepCheck_Analyzer& analyzer, const TopoDS_Shape& shape, int limit) {
  std::ostringstream m;
  int found = 0;
  for (const TopAbs_ShapeEnum type : {TopAbs_SOLID, TopAbs_SHELL, TopAbs_FACE, TopAbs_WIRE, TopAbs_EDGE, TopAbs_VERTEX}) {
    TopTools_IndexedMapOfShape subs;
    TopExp::MapShapes(shape, type, subs);
    for (int i = 1; i <= subs.Extent() && found < limit; ++i) {
      const Handle(BRepCheck_Result)& result = analyzer.Result(subs(i));
      if (result.IsNull()) continue;
      for (BRepCheck_ListIteratorOfListOfStatus it(result->Status()); it.More() && found < limit; it.Next()) {
        if (it.Value() == BRepCheck_NoError) continue;
        if (found++) m << "; ";
        m << type_name(type) << ' ' << i - 1 << ": ";
        BRepCheck::Print(it.Value(), m);
      }
    }
  }
  std::string s = m.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s)
    if (c == '\n') c = ' ';
  return s.empty() ? "BRepCheck_Analyzer reports the shape invalid" : s;
}

//! The face's surface when the face is all of it: a polynomial, non-periodic B-spline surface
//! without location, bounded by one wire of straight pcurves that runs once counterclockwise
//! around the surface's parameter rectangle (as build_brep makes them). Null otherwise.
Handle(Geom_BSplineSurface) untrimmed_bspline(const TopoDS_Face& face) {
  TopLoc_Location location;
  Handle(Geom_BSplineSurface) s = Handle(Geom_BSplineSurface)::DownCast(BRep_Tool::Surface(face, location));
  if (s.IsNull() || !location.IsIdentity() || s->IsURational() || s->IsVRational() || s->IsUPeriodic() || s->IsVPeriodic())
    return {};
  double u0, u1, v0, v1;
  s->Bounds(u0, u1, v0, v1);
  const double du = u1 - u0, dv = v1 - v0, eps = 1e-12 * (du + dv);
  const TopoDS_Face forward = TopoDS::Face(face.Oriented(TopAbs_FORWARD));
  int wires = 0;
  for (TopoDS_Iterator it(forward); it.More(); it.Next()) ++wires;
  if (wires != 1) return {};
  // Each pcurve a segment along one side of the rectangle; their lengths add up to its perimeter
  // and their signed area (shoelace, in the wire's direction) to its area.
  double length = 0, area2 = 0;
  for (TopExp_Explorer e(forward, TopAbs_EDGE); e.More(); e.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(e.Current());
    double f, l;
    const Handle(Geom2d_Line) line = Handle(Geom2d_Line)::DownCast(BRep_Tool::CurveOnSurface(edge, forward, f, l));
    if (line.IsNull() || !std::isfinite(f) || !std::isfinite(l)) return {};
    gp_Pnt2d a = line->Value(f), b = line->Value(l);
    if (edge.Orientation() == TopAbs_REVERSED) std::swap(a, b);
    auto at = [&](double x, double y) { return std::abs(x - y) <= eps; };
    const bool on_side = (at(a.X(), u0) && at(b.X(), u0)) || (at(a.X(), u1) && at(b.X(), u1)) ||
                         (at(a.Y(), v0) && at(b.Y(), v0)) || (at(a.Y(), v1) && at(b.Y(), v1));
    if (!on_side) return {};
    length += a.Distance(b);
    area2 += (a.X() - u0) * (b.Y() - v0) - (b.X() - u0) * (a.Y() - v0);
  }
  if (std::abs(length - 2 * (du + dv)) > eps || std::abs(area2 - 2 * du * dv) > eps * (du + dv)) return {};
  return s;
}

//! Basis functions of one direction of `s` and their derivatives at the Gauss nodes of every knot
//! span: for span k, node g: first[k * nodes + g] and values/derivatives[(k * nodes + g) * order + i].
struct SpanBasis {
  int order = 0, nodes = 0;
  std::vector<int> first;  // 0-based index of the first non-zero basis function
  std::vector<double> weight, value, derivative;
};

SpanBasis span_basis(const TColStd_Array1OfReal& knots, const TColStd_Array1OfReal& flat, int degree, int nodes) {
  SpanBasis b;
  b.order = degree + 1;
  b.nodes = nodes;
  math_Vector x(1, nodes), w(1, nodes);
  math::GaussPoints(nodes, x);
  math::GaussWeights(nodes, w);
  math_Matrix basis(1, 2, 1, b.order);
  for (int k = knots.Lower(); k < knots.Upper(); ++k) {
    const double a = knots(k), h = knots(k + 1) - a;
    for (int g = 1; g <= nodes; ++g) {
      int first = 0;
      if (BSplCLib::EvalBsplineBasis(1, b.order, flat, a + 0.5 * h * (x(g) + 1.0), first, basis) != 0) return {};
      b.first.push_back(first - flat.Lower());
      b.weight.push_back(0.5 * h * w(g));
      for (int i = 1; i <= b.order; ++i) {
        b.value.push_back(basis(1, i));
        b.derivative.push_back(basis(2, i));
      }
    }
  }
  return b;
}

//! (1/3) of the integral of S . (S_u x S_v) over the surface's domain: Gauss-Legendre on every knot
//! span with ceil(3 p / 2) nodes per direction, exact for the integrand (a polynomial of degree
//! 3 p - 1 in each parameter). Nullopt when OpenCASCADE's basis evaluation fails.
std::optional<double> surface_volume_integral(const Geom_BSplineSurface& s) {
  const int pu = s.UDegree(), pv = s.VDegree();
  TColStd_Array1OfReal ku(1, s.NbUKnots()), kv(1, s.NbVKnots());
  TColStd_Array1OfReal fu(1, s.NbUPoles() + pu + 1), fv(1, s.NbVPoles() + pv + 1);
  s.UKnots(ku);
  s.VKnots(kv);
  s.UKnotSequence(fu);
  s.VKnotSequence(fv);
  const SpanBasis bu = span_basis(ku, fu, pu, (3 * pu + 1) / 2), bv = span_basis(kv, fv, pv, (3 * pv + 1) / 2);
  if (bu.order == 0 || bv.order == 0 || bu.first.empty() || bv.first.empty()) return std::nullopt;
  const TColgp_Array2OfPnt& poles = s.Poles();
  const int r0 = poles.LowerRow(), c0 = poles.LowerCol();
  double sum = 0;
  for (std::size_t a = 0; a < bu.first.size(); ++a)
    for (std::size_t b = 0; b < bv.first.size(); ++b) {
      gp_XYZ x(0, 0, 0), xu(0, 0, 0), xv(0, 0, 0);
      for (int i = 0; i < bu.order; ++i) {
        gp_XYZ row(0, 0, 0), row_v(0, 0, 0);
        for (int j = 0; j < bv.order; ++j) {
          const gp_XYZ& p = poles(r0 + bu.first[a] + i, c0 + bv.first[b] + j).XYZ();
          row += bv.value[b * static_cast<std::size_t>(bv.order) + static_cast<std::size_t>(j)] * p;
          row_v += bv.derivative[b * static_cast<std::size_t>(bv.order) + static_cast<std::size_t>(j)] * p;
        }
        const double nu = bu.value[a * static_cast<std::size_t>(bu.order) + static_cast<std::size_t>(i)];
        x += nu * row;
        xv += nu * row_v;
        xu += bu.derivative[a * static_cast<std::size_t>(bu.order) + static_cast<std::size_t>(i)] * row;
      }
      sum += bu.weight[a] * bv.weight[b] * x.Dot(xu.Crossed(xv));
    }
  return sum / 3.0;
}

//! The solid's volume by the divergence theorem over its faces when every face is untrimmed_bspline
//! (exact up to round-off, as BRepGProp's); nullopt otherwise.
std::optional<double> bspline_solid_volume(const TopoDS_Shape& solid) {
  double volume = 0;
  for (TopExp_Explorer e(solid, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Face& face = TopoDS::Face(e.Current());
    const Handle(Geom_BSplineSurface) s = untrimmed_bspline(face);
    if (s.IsNull()) return std::nullopt;
    const std::optional<double> v = surface_volume_integral(*s);
    if (!v) return std::nullopt;
    volume += face.Orientation() == TopAbs_REVERSED ? -*v : *v;
  }
  return volume;
}

double gprop_volume(const TopoDS_Shape& solid, double relative_error = 0) {
  GProp_GProps props;
  if (relative_error > 0) BRepGProp::VolumeProperties(solid, props, relative_error);
  else BRepGProp::VolumeProperties(solid, props);
  return props.Mass();
}

}  // namespace

double general_solid_volume(const BrepShape& brep, double relative_error) {
  detail::silence_occt();
  const TopoDS_Shape& shape = brep.impl().shape;
  double volume = 0;
  if (shape.IsNull()) return volume;
  TopTools_IndexedMapOfShape solids;
  TopExp::MapShapes(shape, TopAbs_SOLID, solids);
  for (int i = 1; i <= solids.Extent(); ++i) volume += gprop_volume(solids(i), relative_error);
  return volume;
}

ShapeSummary summarize_shape(const BrepShape& brep) {
  detail::silence_occt();
  const TopoDS_Shape& shape = brep.impl().shape;
  ShapeSummary s;
  if (shape.IsNull()) {
    s.check_message = "the shape is empty";
    return s;
  }
  s.faces = count(shape, TopAbs_FACE);
  TopTools_IndexedMapOfShape solids;
  TopExp::MapShapes(shape, TopAbs_SOLID, solids);
  s.solids = static_cast<std::size_t>(solids.Extent());
  for (int i = 1; i <= solids.Extent(); ++i) {
    const std::optional<double> exact = bspline_solid_volume(solids(i));
    s.volume += exact ? *exact : gprop_volume(solids(i));
  }
  TopTools_IndexedMapOfShape shells;
  TopExp::MapShapes(shape, TopAbs_SHELL, shells);
  s.shells = static_cast<std::size_t>(shells.Extent());
  for (int i = 1; i <= shells.Extent(); ++i)
    if (BRep_Tool::IsClosed(shells(i))) ++s.closed_shells;

  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndUniqueAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  for (int i = 1; i <= edge_faces.Extent(); ++i) {
    const TopoDS_Edge& e = TopoDS::Edge(edge_faces.FindKey(i));
    const TopTools_ListOfShape& faces = edge_faces(i);
    if (BRep_Tool::Degenerated(e) || faces.Extent() != 1) continue;
    if (BRep_Tool::IsClosed(e, TopoDS::Face(faces.First()))) continue;  // a seam
    ++s.free_edges;
  }
  if (s.free_edges > 0) {
    ShapeAnalysis_FreeBounds bounds(shape, Standard_False, Standard_False);
    const std::size_t closed = count(bounds.GetClosedWires(), TopAbs_WIRE);
    s.open_free_edge_chains = count(bounds.GetOpenWires(), TopAbs_WIRE);
    s.free_edge_loops = closed + s.open_free_edge_chains;
  }

  BRepCheck_Analyzer analyzer(shape, Standard_True, Standard_True);
  s.valid = analyzer.IsValid();
  if (!s.valid) s.check_message = check_problems(analyzer, shape, 5);
  return s;
}

}  // namespace meshfit
