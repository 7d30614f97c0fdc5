#include "meshfit/export/brep_shape.h"

#include <sstream>

#include <BRepCheck.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepCheck_ListOfStatus.hxx>
#include <BRepCheck_Result.hxx>
#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <ShapeAnalysis_FreeBounds.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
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

}  // namespace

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
    GProp_GProps props;
    BRepGProp::VolumeProperties(solids(i), props);
    s.volume += props.Mass();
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
