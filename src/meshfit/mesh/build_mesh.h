#pragma once
//! \file
//! From a PolygonSoup to a SurfaceMesh: every problem found is reported with counts and the
//! first few offending faces; safe repairs are applied and reported, the rest refused.

#include <optional>
#include <string>
#include <vector>

#include "meshfit/mesh/polygon_soup.h"
#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

enum class MeshProblem {
  empty_mesh,               //!< no faces (refused)
  non_finite_coordinate,    //!< NaN or infinite position used by a face (refused)
  index_out_of_range,       //!< face index < 0 or >= #V (refused)
  too_few_vertices,         //!< a face with fewer than 3 indices (dropped)
  repeated_vertex,          //!< a face naming one vertex twice (repeats removed; dropped if < 3 left)
  polygon,                  //!< a face with more than 3 sides (triangulated)
  coincident_vertices,      //!< STL vertices at the same position (merged)
  zero_area_face,           //!< a triangle of zero area (dropped)
  duplicate_face,           //!< a face with the same vertices as an earlier one (dropped)
  non_manifold_edge,        //!< an edge with 3 or more faces (refused; cut into sheets with repair)
  inconsistent_orientation, //!< neighbours traverse their shared edge the same way (faces flipped)
  non_orientable,           //!< no consistent orientation exists (refused)
  inward_orientation,       //!< a closed component whose normals point inward (flipped)
  non_manifold_vertex,      //!< faces around a vertex form several fans (refused; split with repair)
  isolated_vertex,          //!< a vertex no face uses (dropped)
  several_components,       //!< more than one connected component (reported, kept)
};

//! Stable lowercase name ("non_manifold_edge") used in JSON and messages.
const char* problem_name(MeshProblem kind);

enum class ProblemAction { refused, repaired, noted };

//! One kind of problem with its count and where it was seen.
struct ProblemReport {
  MeshProblem kind;
  ProblemAction action;
  std::size_t count = 0;
  std::vector<std::size_t> first_faces;  //!< up to 5 soup face indices (for vertex problems: vertex indices)
  std::string message;                   //!< full sentence naming the file, problem and where
};

struct BuildOptions {
  //! Split non-manifold (pinched) vertices into one vertex per fan instead of refusing.
  bool split_non_manifold_vertices = false;
  //! Cut the surface along edges of 3 or more faces instead of refusing: every face there keeps
  //! the edge as a boundary edge of its own, so the surface falls into manifold sheets that are
  //! oriented each on its own. The vertices the sheets then share are pinched: this implies
  //! `split_non_manifold_vertices`.
  bool cut_non_manifold_edges = false;
  //! Merge coincident vertices: by default only when the soup asks for it (STL).
  std::optional<bool> merge_coincident_vertices;
  //! Flip closed components whose signed volume is negative so normals point outward.
  bool orient_closed_outward = true;

  //! The repairs of `--repair` (the tool, the editor and the Python module): cut non-manifold
  //! edges and split pinched vertices, or refuse both.
  void set_repair(bool on) { split_non_manifold_vertices = cut_non_manifold_edges = on; }
};

struct BuildResult {
  SurfaceMesh mesh;                      //!< valid only when `usable()`
  std::vector<ProblemReport> problems;   //!< every problem, in the order of the enum
  std::vector<std::size_t> face_origin;  //!< per mesh face, the soup face it came from
  std::vector<std::size_t> vertex_origin;  //!< per mesh vertex, the soup vertex it came from
  bool usable() const;
  //! All refused problems' messages, one per line.
  std::string refusal() const;
};

//! Checks and repairs; never throws on bad geometry or topology (see BuildResult::problems).
BuildResult build_mesh(const PolygonSoup& soup, const BuildOptions& options = {});
//! As above; the soup's positions may be moved into the mesh (no copy), leaving `soup.positions` empty.
BuildResult build_mesh(PolygonSoup&& soup, const BuildOptions& options = {});

//! build_mesh, and throw when the result is not usable.
//! \throw InvalidInputError or TopologyError with every refused problem in the message.
BuildResult build_mesh_or_throw(const PolygonSoup& soup, const BuildOptions& options = {});
//! As above, moving the soup's positions into the mesh when it can.
BuildResult build_mesh_or_throw(PolygonSoup&& soup, const BuildOptions& options = {});

//! Throws as build_mesh_or_throw when `result` has a refused problem; does nothing otherwise.
void throw_if_unusable(const BuildResult& result);

}  // namespace meshfit
