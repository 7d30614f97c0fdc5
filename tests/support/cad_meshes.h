#pragma once
//! \file
//! CAD meshes made in code, for the tests and benchmarks: OpenCASCADE solids of the kinds a
//! modeller exports (boxes with through-holes, fillets and chamfers, boolean unions and
//! differences, revolved and extruded profiles, thin walls, gear-like teeth, a part of several
//! bodies), tessellated by BRepMesh_IncrementalMesh at a coarse and a fine deflection and written
//! as binary STL, as a modeller's STL export would be: long thin triangles, fans around holes,
//! sharp creases. Deterministic: the same name gives the same bytes.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace meshfit::test {

//! One generated mesh: its solid and the tessellation's fineness.
struct CadMeshSpec {
  std::string name;         //!< "<solid>-<coarse|fine>", also the STL's file stem
  std::string solid;        //!< the solid's name
  std::string description;  //!< what the solid is, one line
  bool fine = false;        //!< fine deflection (else coarse)
};

//! Every generated mesh, in a fixed order (each solid coarse, then fine).
std::vector<CadMeshSpec> cad_mesh_specs();

//! A tessellation as an indexed triangle list: the faces' own triangulations welded along the
//! shared edges (nodes closer than 1e-9 of the diagonal are one vertex), triangles oriented as the
//! solid's faces (outward).
struct CadTriangles {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles;
};

//! Builds and tessellates `spec`'s solid.
//! \throw std::runtime_error naming the solid when OpenCASCADE fails to build or mesh it.
CadTriangles make_cad_mesh(const CadMeshSpec& spec);

//! Writes `mesh` as binary STL (80-byte header naming it, float32 little-endian).
void write_binary_stl(const CadTriangles& mesh, const std::string& header, const std::filesystem::path& path);

}  // namespace meshfit::test
