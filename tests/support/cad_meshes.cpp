#include "support/cad_meshes.h"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepFilletAPI_MakeChamfer.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepOffsetAPI_MakeThickSolid.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeRevol.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <BRepAdaptor_Curve.hxx>
#include <Bnd_Box.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <Poly_Triangulation.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Ax1.hxx>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>
#include <gp_Pnt.hxx>
#include <gp_Trsf.hxx>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace meshfit::test {
namespace {

using Shape = TopoDS_Shape;

Shape cut(const Shape& a, const Shape& b) {
  BRepAlgoAPI_Cut op(a, b);
  if (!op.IsDone()) throw std::runtime_error("boolean difference failed");
  return op.Shape();
}

Shape fuse(const Shape& a, const Shape& b) {
  BRepAlgoAPI_Fuse op(a, b);
  if (!op.IsDone()) throw std::runtime_error("boolean union failed");
  op.SimplifyResult();  // one face per plane or cylinder where the union meets them side by side
  return op.Shape();
}

Shape cylinder_z(double x, double y, double z0, double r, double h) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, z0), gp::DZ()), r, h).Shape();
}

Shape box(double x0, double y0, double z0, double dx, double dy, double dz) {
  return BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), dx, dy, dz).Shape();
}

// The planar face of a closed polygon in the plane z = 0 (xy pairs) or, with `xz`, y = 0.
TopoDS_Face polygon_face(const std::vector<std::array<double, 2>>& p, bool xz = false) {
  BRepBuilderAPI_MakePolygon poly;
  for (const auto& q : p) poly.Add(xz ? gp_Pnt(q[0], 0, q[1]) : gp_Pnt(q[0], q[1], 0));
  poly.Close();
  return BRepBuilderAPI_MakeFace(poly.Wire(), true).Face();
}

Shape extrude_z(const TopoDS_Face& f, double h) { return BRepPrimAPI_MakePrism(f, gp_Vec(0, 0, h)).Shape(); }

// Edges of `s` whose every point lies where `keep` says (tested at the ends and the middle).
template <class Keep>
std::vector<TopoDS_Edge> edges_where(const Shape& s, Keep keep) {
  std::vector<TopoDS_Edge> out;
  for (TopExp_Explorer e(s, TopAbs_EDGE); e.More(); e.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(e.Current());
    BRepAdaptor_Curve c(edge);
    const double t0 = c.FirstParameter(), t1 = c.LastParameter();
    if (keep(c.Value(t0)) && keep(c.Value(0.5 * (t0 + t1))) && keep(c.Value(t1))) out.push_back(edge);
  }
  return out;
}

Shape fillet(const Shape& s, double r, const std::vector<TopoDS_Edge>& edges) {
  BRepFilletAPI_MakeFillet op(s);
  for (const auto& e : edges) op.Add(r, e);
  op.Build();
  if (!op.IsDone()) throw std::runtime_error("fillet failed");
  return op.Shape();
}

Shape chamfer(const Shape& s, double d, const std::vector<TopoDS_Edge>& edges) {
  BRepFilletAPI_MakeChamfer op(s);
  for (const auto& e : edges) op.Add(d, e);
  op.Build();
  if (!op.IsDone()) throw std::runtime_error("chamfer failed");
  return op.Shape();
}

std::vector<TopoDS_Edge> all_edges(const Shape& s) {
  return edges_where(s, [](const gp_Pnt&) { return true; });
}

Shape revolve_z(const std::vector<std::array<double, 2>>& rz, double degrees = 360) {
  const TopoDS_Face f = polygon_face(rz, true);
  const gp_Ax1 axis(gp_Pnt(0, 0, 0), gp::DZ());
  if (degrees >= 360) return BRepPrimAPI_MakeRevol(f, axis).Shape();
  return BRepPrimAPI_MakeRevol(f, axis, degrees * std::numbers::pi / 180).Shape();
}

// The solids, each a function of nothing: the same shape every call.
struct Solid {
  const char* name;
  const char* description;
  std::function<Shape()> make;
};

std::vector<Solid> solids() {
  return {
      {"box-hole", "60x40x20 box with a through-hole of radius 8",
       [] { return cut(box(0, 0, 0, 60, 40, 20), cylinder_z(30, 20, -1, 8, 22)); }},
      {"plate-two-holes", "80x40x10 plate with through-holes of radii 5 and 9",
       [] { return cut(cut(box(0, 0, 0, 80, 40, 10), cylinder_z(20, 20, -1, 5, 12)), cylinder_z(55, 20, -1, 9, 12)); }},
      {"fillet-box", "50x30x20 box, every edge filleted with radius 4",
       [] {
         const Shape b = box(0, 0, 0, 50, 30, 20);
         return fillet(b, 4, all_edges(b));
       }},
      {"chamfer-box", "50x30x20 box with a through-hole of radius 6, every edge (the hole's too) chamfered by 2",
       [] {
         const Shape b = cut(box(0, 0, 0, 50, 30, 20), cylinder_z(25, 15, -1, 6, 22));
         return chamfer(b, 2, all_edges(b));
       }},
      {"rounded-plate-hole", "60x60x8 plate, its four vertical edges filleted with radius 10, a central hole of radius 10",
       [] {
         const Shape b = box(0, 0, 0, 60, 60, 8);
         const Shape f = fillet(b, 10, edges_where(b, [](const gp_Pnt& p) {
                                  return (std::abs(p.X()) < 1e-9 || std::abs(p.X() - 60) < 1e-9) &&
                                         (std::abs(p.Y()) < 1e-9 || std::abs(p.Y() - 60) < 1e-9);
                                }));
         return cut(f, cylinder_z(30, 30, -1, 10, 10));
       }},
      {"boss-union", "60x60x10 plate with a cylindrical boss of radius 12 and height 25 fused on top",
       [] { return fuse(box(0, 0, 0, 60, 60, 10), cylinder_z(30, 30, 5, 12, 30)); }},
      {"pipe-cross", "three orthogonal cylinders of radius 5 and length 40 fused (intersection curves)",
       [] {
         const Shape z = cylinder_z(0, 0, -20, 5, 40);
         const Shape x = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(-20, 0, 0), gp::DX()), 5, 40).Shape();
         const Shape y = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, -20, 0), gp::DY()), 4, 40).Shape();
         return fuse(fuse(z, x), y);
       }},
      {"slotted-cylinder", "cylinder of radius 20 and height 40 with a 10 wide slot cut across its top",
       [] { return cut(cylinder_z(0, 0, 0, 20, 40), box(-25, -5, 25, 50, 10, 20)); }},
      {"drilled-sphere", "sphere of radius 20 with a through-hole of radius 6 and a flat cut below",
       [] {
         const Shape s = BRepPrimAPI_MakeSphere(gp_Pnt(0, 0, 0), 20).Shape();
         return cut(cut(s, cylinder_z(0, 0, -25, 6, 50)), box(-25, -25, -30, 50, 50, 15));
       }},
      {"revolved-vase", "a vase: a profile of 9 segments revolved about the axis",
       [] { return revolve_z({{0, 0}, {15, 0}, {18, 5}, {12, 20}, {9, 35}, {14, 50}, {13, 52}, {8, 37}, {0, 37}}); }},
      {"stepped-shaft", "a turned shaft of four diameters with a groove, revolved, its ends chamfered",
       [] {
         const Shape s = revolve_z({{0, 0}, {10, 0}, {10, 20}, {7, 20}, {7, 23}, {10, 23}, {10, 30}, {15, 30}, {15, 45}, {6, 45}, {6, 70}, {0, 70}});
         return chamfer(s, 1, edges_where(s, [](const gp_Pnt& p) { return std::abs(p.Z()) < 1e-9 || std::abs(p.Z() - 70) < 1e-9; }));
       }},
      {"extruded-l", "an L-shaped profile 50x40 with 8 thick legs, extruded by 30, its inner corner filleted with radius 5",
       [] {
         const Shape l = extrude_z(polygon_face({{0, 0}, {50, 0}, {50, 8}, {8, 8}, {8, 40}, {0, 40}}), 30);
         return fillet(l, 5, edges_where(l, [](const gp_Pnt& p) { return std::abs(p.X() - 8) < 1e-9 && std::abs(p.Y() - 8) < 1e-9; }));
       }},
      {"extruded-slot", "a slot profile (two half circles joined by lines) with a round hole, extruded by 12",
       [] {
         BRepBuilderAPI_MakeWire w;
         const double r = 10, l = 40;
         w.Add(BRepBuilderAPI_MakeEdge(gp_Pnt(0, -r, 0), gp_Pnt(l, -r, 0)).Edge());
         w.Add(BRepBuilderAPI_MakeEdge(GC_MakeArcOfCircle(gp_Pnt(l, -r, 0), gp_Pnt(l + r, 0, 0), gp_Pnt(l, r, 0)).Value()).Edge());
         w.Add(BRepBuilderAPI_MakeEdge(gp_Pnt(l, r, 0), gp_Pnt(0, r, 0)).Edge());
         w.Add(BRepBuilderAPI_MakeEdge(GC_MakeArcOfCircle(gp_Pnt(0, r, 0), gp_Pnt(-r, 0, 0), gp_Pnt(0, -r, 0)).Value()).Edge());
         const Shape s = extrude_z(BRepBuilderAPI_MakeFace(w.Wire(), true).Face(), 12);
         return cut(s, cylinder_z(l, 0, -1, 4, 14));
       }},
      {"thin-tube", "a tube of outer radius 20, wall 0.8 and length 60 (a thin wall)",
       [] { return cut(cylinder_z(0, 0, 0, 20, 60), cylinder_z(0, 0, -1, 19.2, 62)); }},
      {"thin-cup", "a cylinder of radius 15 and height 20 hollowed to a 1 thick wall, open at the top",
       [] {
         const Shape b = cylinder_z(0, 0, 0, 15, 20);
         TopTools_ListOfShape open;
         for (TopExp_Explorer e(b, TopAbs_FACE); e.More(); e.Next()) {
           Bnd_Box bb;
           BRepBndLib::Add(e.Current(), bb);
           double x0, y0, z0, x1, y1, z1;
           bb.Get(x0, y0, z0, x1, y1, z1);
           if (z0 > 19.9) open.Append(e.Current());
         }
         BRepOffsetAPI_MakeThickSolid op;
         op.MakeThickSolidByJoin(b, open, -1.0, 1e-6);
         if (!op.IsDone()) throw std::runtime_error("thick solid failed");
         return op.Shape();
       }},
      {"gear", "a spur-gear-like disc of 18 trapezoid teeth, outer radius 30, 10 thick, with a bore of radius 8",
       [] {
         std::vector<std::array<double, 2>> p;
         const int teeth = 18;
         const double root = 25, tip = 30;
         for (int k = 0; k < teeth; ++k) {
           const double a = 2 * std::numbers::pi * k / teeth, step = 2 * std::numbers::pi / teeth;
           for (const auto& [t, r] : std::vector<std::pair<double, double>>{{0.0, root}, {0.3, tip}, {0.55, tip}, {0.85, root}}) {
             p.push_back({r * std::cos(a + t * step), r * std::sin(a + t * step)});
           }
         }
         return cut(extrude_z(polygon_face(p), 10), cylinder_z(0, 0, -1, 8, 12));
       }},
      {"multi-body", "a part of two bodies: a flanged bushing and a separate filleted block beside it",
       [] {
         const Shape bushing = cut(fuse(cylinder_z(0, 0, 0, 15, 4), cylinder_z(0, 0, 0, 9, 20)), cylinder_z(0, 0, -1, 6, 22));
         const Shape b = box(25, -10, 0, 30, 20, 12);
         const Shape block = fillet(b, 3, edges_where(b, [](const gp_Pnt& p) { return std::abs(p.Z() - 12) < 1e-9; }));
         TopoDS_Compound c;
         BRep_Builder builder;
         builder.MakeCompound(c);
         builder.Add(c, bushing);
         builder.Add(c, block);
         return Shape(c);
       }},
      {"pipe-elbow", "a 90 degree pipe elbow: a disc of radius 6 revolved about an axis 20 away",
       [] {
         const gp_Circ circle(gp_Ax2(gp_Pnt(20, 0, 0), gp::DY()), 6);
         const TopoDS_Wire w = BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(circle).Edge()).Wire();
         const TopoDS_Face f = BRepBuilderAPI_MakeFace(w, true).Face();
         return BRepPrimAPI_MakeRevol(f, gp_Ax1(gp_Pnt(0, 0, 0), gp::DZ()), std::numbers::pi / 2).Shape();
       }},
      {"countersunk-plate", "a 50x50x10 plate with a countersunk hole (cone and cylinder cut) and chamfered top edges",
       [] {
         const Shape b = box(-25, -25, 0, 50, 50, 10);
         const Shape c = chamfer(b, 2, edges_where(b, [](const gp_Pnt& p) { return std::abs(p.Z() - 10) < 1e-9; }));
         const Shape cone = BRepPrimAPI_MakeCone(gp_Ax2(gp_Pnt(0, 0, 5), gp::DZ()), 4, 10, 6).Shape();
         return cut(cut(c, cone), cylinder_z(0, 0, -1, 4, 12));
       }},
  };
}

double diagonal_of(const Shape& s) {
  Bnd_Box b;
  BRepBndLib::Add(s, b);
  double x0, y0, z0, x1, y1, z1;
  b.Get(x0, y0, z0, x1, y1, z1);
  return std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (z1 - z0) * (z1 - z0));
}

// Points within `tol` of an earlier one become it (a grid of cells of size tol, the 27 around).
class Welder {
 public:
  explicit Welder(double tol) : tol_(tol) {}
  int add(const gp_Pnt& p, std::vector<std::array<double, 3>>& points) {
    const std::int64_t cx = cell(p.X()), cy = cell(p.Y()), cz = cell(p.Z());
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(std::make_tuple(cx + dx, cy + dy, cz + dz));
          if (it == cells_.end()) continue;
          for (const int v : it->second) {
            const auto& q = points[static_cast<std::size_t>(v)];
            if (std::abs(q[0] - p.X()) <= tol_ && std::abs(q[1] - p.Y()) <= tol_ && std::abs(q[2] - p.Z()) <= tol_) return v;
          }
        }
    const int v = static_cast<int>(points.size());
    points.push_back({p.X(), p.Y(), p.Z()});
    cells_[std::make_tuple(cx, cy, cz)].push_back(v);
    return v;
  }

 private:
  std::int64_t cell(double x) const { return static_cast<std::int64_t>(std::floor(x / tol_)); }
  double tol_;
  std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, std::vector<int>> cells_;
};

}  // namespace

std::vector<CadMeshSpec> cad_mesh_specs() {
  std::vector<CadMeshSpec> out;
  for (const Solid& s : solids())
    for (const bool fine : {false, true}) out.push_back({std::string(s.name) + (fine ? "-fine" : "-coarse"), s.name, s.description, fine});
  return out;
}

CadTriangles make_cad_mesh(const CadMeshSpec& spec) {
  for (const Solid& s : solids()) {
    if (spec.solid != s.name) continue;
    try {
      const Shape shape = s.make();
      const double diagonal = diagonal_of(shape);
      // Coarse: a modeller's default export (deflection 0.5 % of the size, 30 degrees); fine: a
      // tenth of that deflection and 12 degrees.
      const double deflection = (spec.fine ? 5e-4 : 5e-3) * diagonal;
      const double angle = (spec.fine ? 12.0 : 30.0) * std::numbers::pi / 180;
      BRepMesh_IncrementalMesh mesher(shape, deflection, false, angle, false);
      if (!mesher.IsDone()) throw std::runtime_error("BRepMesh_IncrementalMesh failed");
      CadTriangles out;
      Welder weld(1e-9 * diagonal);
      for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) {
        const TopoDS_Face& face = TopoDS::Face(e.Current());
        TopLoc_Location loc;
        const Handle(Poly_Triangulation) t = BRep_Tool::Triangulation(face, loc);
        if (t.IsNull()) throw std::runtime_error("a face has no triangulation");
        std::vector<int> node(static_cast<std::size_t>(t->NbNodes()) + 1);
        for (int i = 1; i <= t->NbNodes(); ++i) node[static_cast<std::size_t>(i)] = weld.add(t->Node(i).Transformed(loc.Transformation()), out.points);
        const bool reversed = face.Orientation() == TopAbs_REVERSED;
        for (int i = 1; i <= t->NbTriangles(); ++i) {
          int a, b, c;
          t->Triangle(i).Get(a, b, c);
          if (reversed) std::swap(b, c);
          const std::array<int, 3> tri{node[static_cast<std::size_t>(a)], node[static_cast<std::size_t>(b)], node[static_cast<std::size_t>(c)]};
          // Nodes that are one point (a degenerate edge, a pole) leave no triangle.
          if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) continue;
          out.triangles.push_back(tri);
        }
      }
      return out;
    } catch (const Standard_Failure& f) {
      throw std::runtime_error("cad mesh " + spec.name + ": OpenCASCADE: " + f.GetMessageString());
    } catch (const std::runtime_error& f) {
      throw std::runtime_error("cad mesh " + spec.name + ": " + f.what());
    }
  }
  throw std::runtime_error("no cad solid named " + spec.solid);
}

void write_binary_stl(const CadTriangles& mesh, const std::string& header, const std::filesystem::path& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  char head[80] = {};
  std::memcpy(head, header.data(), std::min<std::size_t>(header.size(), sizeof head));
  f.write(head, sizeof head);
  const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
  f.write(reinterpret_cast<const char*>(&n), 4);  // little-endian hosts only (x86-64, aarch64)
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.points[static_cast<std::size_t>(t[0])];
    const auto& b = mesh.points[static_cast<std::size_t>(t[1])];
    const auto& c = mesh.points[static_cast<std::size_t>(t[2])];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double nrm[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    float record[12];
    for (int k = 0; k < 3; ++k) {
      record[k] = static_cast<float>(len > 0 ? nrm[k] / len : 0.0);
      record[3 + k] = static_cast<float>(a[static_cast<std::size_t>(k)]);
      record[6 + k] = static_cast<float>(b[static_cast<std::size_t>(k)]);
      record[9 + k] = static_cast<float>(c[static_cast<std::size_t>(k)]);
    }
    f.write(reinterpret_cast<const char*>(record), sizeof record);
    const std::uint16_t attribute = 0;
    f.write(reinterpret_cast<const char*>(&attribute), 2);
  }
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace meshfit::test
