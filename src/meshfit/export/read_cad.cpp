#include "meshfit/export/read_cad.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include <tbb/parallel_for.h>

#include <BRepBndLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <Bnd_Box.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Poly_PolygonOnTriangulation.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <BRep_Tool.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <Extrema_GenLocateExtPS.hxx>
#include <Extrema_POnSurf.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Vertex.hxx>

#include "meshfit/core/error.h"
#include "meshfit/export/detail/occt_shape.h"

namespace meshfit {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

template <class Reader>
TopoDS_Shape read_with(Reader& reader, const std::filesystem::path& path, const char* kind) {
  if (!std::filesystem::is_regular_file(path)) throw IoError(path.string() + ": no such file");
  if (reader.ReadFile(path.string().c_str()) != IFSelect_RetDone) throw IoError(path.string() + ": cannot read the " + kind + " file");
  reader.TransferRoots();
  TopoDS_Shape shape = reader.OneShape();
  if (shape.IsNull()) throw IoError(path.string() + ": the " + kind + " file holds no shape");
  return shape;
}

Vec3 vec(const gp_Pnt& p) { return Vec3(p.X(), p.Y(), p.Z()); }

//! The closest point on one face: its surface within its bounds, its edges, its vertices.
class FaceProjector {
 public:
  explicit FaceProjector(const TopoDS_Face& face) {
    double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
    BRepTools::UVBounds(face, u0, u1, v0, v1);
    const Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
    surface_.Init(surface, u0, u1, v0, v1);
    adaptor_.Load(surface, u0, u1, v0, v1);
    bounds_ = {u0, u1, v0, v1};
    TopTools_IndexedMapOfShape edges, vertices;
    TopExp::MapShapes(face, TopAbs_EDGE, edges);
    TopExp::MapShapes(face, TopAbs_VERTEX, vertices);
    for (int i = 1; i <= edges.Extent(); ++i) {
      const TopoDS_Edge& e = TopoDS::Edge(edges(i));
      if (BRep_Tool::Degenerated(e)) continue;
      double first = 0, last = 0;
      const Handle(Geom_Curve) c = BRep_Tool::Curve(e, first, last);
      if (c.IsNull()) continue;
      // Held by pointer: the projector points into itself, so it must not move.
      curves_.push_back(std::make_unique<GeomAPI_ProjectPointOnCurve>());
      curves_.back()->Init(c, first, last);
    }
    for (int i = 1; i <= vertices.Extent(); ++i) vertices_.push_back(vec(BRep_Tool::Pnt(TopoDS::Vertex(vertices(i)))));
  }

  //! `seed`: a (u, v) to start a local search from as well.
  double distance(const Vec3& q, const std::optional<std::array<double, 2>>& seed = std::nullopt) {
    const gp_Pnt p(q.x(), q.y(), q.z());
    double d = std::numeric_limits<double>::infinity();
    surface_.Perform(p);
    if (surface_.IsDone() && surface_.NbPoints() > 0) d = std::min(d, surface_.LowerDistance());
    if (seed) {
      Extrema_GenLocateExtPS local(adaptor_);
      local.Perform(p, std::clamp((*seed)[0], bounds_[0], bounds_[1]), std::clamp((*seed)[1], bounds_[2], bounds_[3]),
                    Standard_True);
      if (local.IsDone()) {
        double u = 0, v = 0;
        local.Point().Parameter(u, v);
        if (u >= bounds_[0] && u <= bounds_[1] && v >= bounds_[2] && v <= bounds_[3]) d = std::min(d, std::sqrt(local.SquareDistance()));
      }
    }
    for (const auto& c : curves_) {
      c->Perform(p);
      if (c->NbPoints() > 0) d = std::min(d, c->LowerDistance());
    }
    for (const Vec3& v : vertices_) d = std::min(d, (v - q).norm());
    return d;
  }

 private:
  GeomAPI_ProjectPointOnSurf surface_;
  GeomAdaptor_Surface adaptor_;
  std::array<double, 4> bounds_{};
  std::vector<std::unique_ptr<GeomAPI_ProjectPointOnCurve>> curves_;
  std::vector<Vec3> vertices_;
};

}  // namespace

BrepShape read_cad(const std::filesystem::path& path, LengthUnit units) {
  detail::silence_occt();
  const std::string ext = lower_extension(path);
  const std::lock_guard lock(detail::data_exchange_mutex());
  if (ext == ".step" || ext == ".stp") {
    STEPControl_Controller::Init();
    Interface_Static::SetCVal("xstep.cascade.unit", detail::step_unit_name(units));
    STEPControl_Reader reader;
    return detail::wrap_shape(read_with(reader, path, "STEP"));
  }
  if (ext == ".iges" || ext == ".igs") {
    IGESControl_Controller::Init();
    Interface_Static::SetCVal("xstep.cascade.unit", detail::step_unit_name(units));
    IGESControl_Reader reader;
    return detail::wrap_shape(read_with(reader, path, "IGES"));
  }
  throw InvalidInputError(path.string() + ": unknown CAD file extension '" + path.extension().string() +
                          "' (use .step, .stp, .iges or .igs)");
}

std::vector<double> distances_to_faces(const BrepShape& shape, const std::vector<Vec3>& points,
                                       const std::vector<std::vector<std::size_t>>& candidate_faces,
                                       const std::vector<FaceSeed>& seeds) {
  detail::silence_occt();
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(shape.impl().shape, TopAbs_FACE, faces);
  const auto n_faces = static_cast<std::size_t>(faces.Extent());
  if (!candidate_faces.empty() && candidate_faces.size() != points.size()) {
    std::ostringstream m;
    m << "distances to faces: " << candidate_faces.size() << " candidate lists for " << points.size() << " points";
    throw InvalidInputError(m.str());
  }
  if (!seeds.empty() && seeds.size() != points.size()) {
    std::ostringstream m;
    m << "distances to faces: " << seeds.size() << " seeds for " << points.size() << " points";
    throw InvalidInputError(m.str());
  }
  for (std::size_t i = 0; i < seeds.size(); ++i)
    if (seeds[i].face != FaceSeed::no_face && seeds[i].face >= n_faces) {
      std::ostringstream m;
      m << "distances to faces: point " << i << "'s seed names face " << seeds[i].face << " of " << n_faces;
      throw InvalidInputError(m.str());
    }
  // Per face, the points to project on it.
  std::vector<std::vector<std::size_t>> face_points(n_faces);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (candidate_faces.empty()) {
      for (auto& fp : face_points) fp.push_back(i);
      continue;
    }
    for (const std::size_t f : candidate_faces[i]) {
      if (f >= n_faces) {
        std::ostringstream m;
        m << "distances to faces: point " << i << " names face " << f << " of " << n_faces;
        throw InvalidInputError(m.str());
      }
      face_points[f].push_back(i);
    }
  }
  std::vector<std::vector<double>> face_distances(n_faces);
  tbb::parallel_for(std::size_t{0}, n_faces, [&](std::size_t f) {
    FaceProjector projector(TopoDS::Face(faces(static_cast<int>(f) + 1)));
    for (const std::size_t i : face_points[f]) {
      std::optional<std::array<double, 2>> seed;
      if (!seeds.empty() && seeds[i].face == f) seed = std::array<double, 2>{seeds[i].u, seeds[i].v};
      face_distances[f].push_back(projector.distance(points[i], seed));
    }
  });
  std::vector<double> result(points.size(), std::numeric_limits<double>::infinity());
  for (std::size_t f = 0; f < n_faces; ++f)
    for (std::size_t k = 0; k < face_points[f].size(); ++k)
      result[face_points[f][k]] = std::min(result[face_points[f][k]], face_distances[f][k]);
  return result;
}

std::vector<FaceTessellation> tessellate_faces(const BrepShape& shape, double relative_deflection) {
  const TopoDS_Shape& s = shape.impl().shape;
  if (s.IsNull()) throw InvalidInputError("tessellate_faces: an empty shape");
  if (!(relative_deflection > 0)) throw InvalidInputError("tessellate_faces: the deflection must be positive");
  Bnd_Box box;
  BRepBndLib::Add(s, box);
  const double diagonal = box.IsVoid() ? 1.0 : std::sqrt(box.SquareExtent());
  BRepMesh_IncrementalMesh mesher(s, relative_deflection * diagonal, false, 0.5, false);
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(s, TopAbs_FACE, faces);
  std::vector<FaceTessellation> result(static_cast<std::size_t>(faces.Extent()));
  for (int i = 1; i <= faces.Extent(); ++i) {
    const TopoDS_Face face = TopoDS::Face(faces(i));
    FaceTessellation& t = result[static_cast<std::size_t>(i - 1)];
    TopLoc_Location location;
    const Handle(Poly_Triangulation) mesh = BRep_Tool::Triangulation(face, location);
    if (mesh.IsNull()) continue;
    const bool reversed = face.Orientation() == TopAbs_REVERSED;
    const Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
    for (int k = 1; k <= mesh->NbNodes(); ++k) {
      t.positions.push_back(vec(mesh->Node(k).Transformed(location.Transformation())));
      Vec3 normal = Vec3::Zero();
      if (mesh->HasUVNodes()) {
        const gp_Pnt2d uv = mesh->UVNode(k);
        GeomLProp_SLProps props(surface, uv.X(), uv.Y(), 1, 1e-12);
        if (props.IsNormalDefined()) {
          const gp_Dir d = props.Normal().Transformed(location.Transformation());
          normal = Vec3(d.X(), d.Y(), d.Z()) * (reversed ? -1.0 : 1.0);
        }
      }
      t.normals.push_back(normal);
    }
    for (int k = 1; k <= mesh->NbTriangles(); ++k) {
      int a = 0, b = 0, c = 0;
      mesh->Triangle(k).Get(a, b, c);
      if (reversed) std::swap(b, c);
      t.triangles.push_back({a - 1, b - 1, c - 1});
    }
    for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next()) {
      const Handle(Poly_PolygonOnTriangulation) polygon = BRep_Tool::PolygonOnTriangulation(TopoDS::Edge(e.Current()), mesh, location);
      if (polygon.IsNull()) continue;
      for (int k = 1; k < polygon->NbNodes(); ++k) t.boundary.push_back({polygon->Node(k) - 1, polygon->Node(k + 1) - 1});
    }
  }
  return result;
}

}  // namespace meshfit
