#pragma once
//! \file
//! An independent check of a written CAD file against the mesh it was fitted to, for the tests.
//! It shares no code with meshfit's fitter or exporter: the file is read with OpenCASCADE's own
//! STEP / IGES readers, distances are OpenCASCADE's surface evaluations and projections
//! (ShapeAnalysis_Surface) and a brute-force bounding-volume tree of point–triangle distances
//! written here, and the seams are measured on the read-back faces' own edges and p-curves.

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace meshfit {
class SurfaceMesh;
}

namespace meshfit::test {

//! A triangle mesh as plain arrays (#V by 3 positions, #F by 3 vertex indices).
struct CheckMesh {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles;
  double diagonal() const;  //!< of the points' bounding box
};

struct CadCheckOptions {
  //! Samples per side of every face's parameter rectangle for surface → mesh (n × n a face) and of
  //! the tessellation that seeds the mesh → surface projection.
  int face_samples = 24;
  //! Samples on every shared edge (its ends included) for the seam gap and angle.
  int edge_samples = 17;
  //! Sewing tolerance for the free-edge count, relative to the mesh's diagonal.
  double sewing_tolerance = 1e-7;
};

//! Distances as fractions of the mesh's bounding-box diagonal; angles in degrees.
struct CadCheck {
  bool read = false;   //!< the reader transferred a shape
  bool valid = false;  //!< BRepCheck_Analyzer on the shape as read
  std::size_t faces = 0, shells = 0, closed_shells = 0, solids = 0;
  std::size_t free_edges = 0;  //!< after sewing every face anew (BRepBuilderAPI_Sewing)
  //! Per mesh vertex, its distance to the nearest face.
  double mesh_to_surface_max = 0, mesh_to_surface_rms = 0;
  //! Per face sample, its distance to the nearest mesh triangle.
  double surface_to_mesh_max = 0, surface_to_mesh_rms = 0;
  //! At samples of every edge two faces share: the distance between the two faces' points at the
  //! edge's p-curves, and the angle between the faces' normals (orientation included).
  std::size_t seam_samples = 0;
  double seam_gap_max = 0;
  double seam_angle_median = 0, seam_angle_p95 = 0, seam_angle_max = 0;
  std::string summary() const;  //!< every figure, for a failing test's message
};

//! The mesh's positions and triangles.
CheckMesh check_mesh(const SurfaceMesh& mesh);

//! Reads the mesh file `path` (OFF, OBJ with triangles, or any format meshfit reads; through the
//! library's reader, which is not the code under check).
CheckMesh check_mesh_from_file(const std::filesystem::path& path);

//! Reads `cad_file` (.step/.stp or .iges/.igs) and measures it against `mesh` (see CadCheck).
CadCheck check_cad_file(const std::filesystem::path& cad_file, const CheckMesh& mesh, const CadCheckOptions& options = {});

}  // namespace meshfit::test
