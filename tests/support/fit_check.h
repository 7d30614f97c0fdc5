#pragma once
//! \file
//! The independent checker's verdict on a fit, as gtest expectations, for every corpus test of the
//! fit: the written STEP file read back by OpenCASCADE against the mesh and the fit's report.

#include <filesystem>

#include <nlohmann/json.hpp>

#include "support/cad_checker.h"

namespace meshfit::test {

//! The report's deviation is each vertex's distance to the surfaces of its own patches, the
//! checker's to the nearest face of the file (never farther): the report may exceed the checker's
//! figure, never fall below it by more than this fraction of it (two projections' disagreement).
inline constexpr double projection_agreement = 0.02;
//! Neighbours share their boundary control points: the read-back faces meet along their shared
//! edges up to the p-curves' own accuracy, this fraction of the diagonal.
inline constexpr double max_seam_gap = 1e-6;

//! Closed components of a triangle mesh (every edge in two triangles) and whether it has a boundary.
struct MeshTopology {
  std::size_t components = 0, closed_components = 0;
  bool has_boundary = false;
  long long euler_characteristic = 0;  //!< vertices used by triangles - edges + triangles
};
MeshTopology mesh_topology(const CheckMesh& mesh);

//! Checks `step` against `mesh` (gtest EXPECTs, every figure in the message): read and valid, one
//! face per patch, a solid per closed component of the mesh, free edges exactly when the mesh has a
//! boundary, shared edges that meet, and a mesh -> surface distance that the report does not
//! understate (`deviation_relative`, its largest vertex deviation over the diagonal).
//! Returns the checker's figures for bounds of the caller's own.
CadCheck expect_step_matches_fit(const std::filesystem::path& step, const CheckMesh& mesh, std::size_t patches, double deviation_relative);

}  // namespace meshfit::test
