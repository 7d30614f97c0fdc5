#pragma once
//! \file
//! Reading STEP and IGES files back with OpenCASCADE (to verify what was written), and distances
//! from points to the faces of a shape.

#include <array>
#include <cstddef>
#include <filesystem>
#include <vector>

#include "meshfit/core/types.h"
#include "meshfit/export/brep_shape.h"
#include "meshfit/export/write_cad.h"

namespace meshfit {

//! Reads a `.step`/`.stp` or `.iges`/`.igs` file (by extension, any case): all its roots as one
//! shape, coordinates in `units` (the file's declared unit converted to it).
//! \throw IoError naming the path when it cannot be read or holds no shape; InvalidInputError for
//!        another extension.
BrepShape read_cad(const std::filesystem::path& path, LengthUnit units = LengthUnit::mm);

//! Per point, its distance to the nearest of the shape's faces (faces numbered in TopExp::MapShapes
//! order, which for a shape from build_brep and its STEP read-back is the patch order): the closest
//! point on each face's surface within its parameter bounds (GeomAPI_ProjectPointOnSurf) or on its
//! edges (GeomAPI_ProjectPointOnCurve) or vertices, so a point beyond a face's boundary gets its
//! distance to the boundary. Exact for untrimmed faces; faces are projected in parallel.
//! `candidate_faces[i]` lists the faces to consider for point i; empty: all faces.
//! \throw InvalidInputError when candidate_faces is neither empty nor one list per point, or names
//!        a face that does not exist.
//! `seeds[i]`, when given (one per point), is a face and a parameter (u, v) on it where point i's
//! closest point is expected (e.g. where the fitter's projection put it): a local search from there
//! (Extrema_GenLocateExtPS, distance criterion, within the face's bounds) is tried as well, so a
//! minimum that the global search's sampling misses on a strongly folded face is still found. A
//! seed with face == no_face is none.
struct FaceSeed {
  static constexpr std::size_t no_face = static_cast<std::size_t>(-1);
  std::size_t face = no_face;
  double u = 0, v = 0;
};
std::vector<double> distances_to_faces(const BrepShape& shape, const std::vector<Vec3>& points,
                                       const std::vector<std::vector<std::size_t>>& candidate_faces = {},
                                       const std::vector<FaceSeed>& seeds = {});

//! One face of a shape as triangles, for pictures: its nodes with the surface's unit normal at each
//! (turned with the face's orientation; zero where undefined), its triangles (counter-clockwise
//! about the normals) and its boundary as segments between nodes.
struct FaceTessellation {
  std::vector<Vec3> positions, normals;
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::array<int, 2>> boundary;
};

//! Every face of `shape` (in TopExp::MapShapes order, the patch order for a meshfit file) meshed by
//! OpenCASCADE (BRepMesh_IncrementalMesh) with a chordal deflection of `relative_deflection` times
//! the shape's bounding-box diagonal.
//! \throw InvalidInputError for an empty shape or a non-positive deflection.
std::vector<FaceTessellation> tessellate_faces(const BrepShape& shape, double relative_deflection = 1e-3);

}  // namespace meshfit
