#pragma once
//! \file
//! User corner points (paper §2.1): reading them and snapping each to the face it lies on, or the
//! nearest face.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "meshfit/mesh/closest_face.h"
#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

//! A corner point as the user gave it.
struct CornerPoint {
  Vec3 position;
  std::string where;  //!< "corners.txt line 4" / "corners.json corner 2", for messages
};

//! Parses corner points: JSON (`{"corners": [[x,y,z], ...]}` or a bare array `[[x,y,z], ...]`)
//! when the text starts with `{` or `[`, otherwise lines of `x y z` with `#` comments and blank
//! lines. An empty list is allowed.
//! \throw InvalidInputError naming `source` and the line or corner index of what is malformed.
std::vector<CornerPoint> parse_corner_points(std::string_view text, const std::string& source);

//! Reads and parses a corner file.
//! \throw IoError when it cannot be read; InvalidInputError as parse_corner_points.
std::vector<CornerPoint> read_corner_points(const std::filesystem::path& path);

struct SnapOptions {
  //! Largest allowed distance from the mesh; by default `relative_tolerance` times the bounding-box diagonal.
  std::optional<double> tolerance;
  double relative_tolerance = 1e-3;
};

//! The largest allowed distance of a corner point from `mesh`: `options.tolerance`, or
//! `relative_tolerance` times the bounding-box diagonal.
double snap_tolerance(const SurfaceMesh& mesh, const SnapOptions& options = {});

//! Where a corner point landed: its closest point on the mesh.
using SnappedCorner = ClosestFace;

//! Finds, for every point, the closest point on the mesh (a uniform grid over face bounding boxes,
//! so many points on a big mesh stay fast).
//! \throw InvalidInputError for the first point farther than the tolerance, naming it (where, coordinates) and its distance.
std::vector<SnappedCorner> snap_corners(const SurfaceMesh& mesh, const std::vector<CornerPoint>& points, const SnapOptions& options = {});

//! The vertex of face f nearest to p (ties: the first of the face's vertices): where a user corner
//! snapped into f puts the layout's corner.
Vertex nearest_vertex_of_face(const SurfaceMesh& mesh, Face f, const Vec3& p);

//! "(x, y, z)" with 10 significant digits, for messages.
std::string point_text(const Vec3& p);

}  // namespace meshfit
