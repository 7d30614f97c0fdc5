#pragma once
//! \file
//! A PLY picture of a mesh's deviation from its fitted surfaces (fit/deviation.h gives the distances).

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

//! The colour scale of write_deviation_ply, for a distance d >= 0 and scale s > 0: t = d / s runs
//! through blue (0, 0, 255) at t = 0, cyan (0, 255, 255) at 1/4, green (0, 255, 0) at 1/2, yellow
//! (255, 255, 0) at 3/4 to red (255, 0, 0) at t = 1, linearly in between (rounded); d > s is
//! magenta (255, 0, 255).
std::array<std::uint8_t, 3> deviation_color(double distance, double scale);

//! Writes `mesh` as binary PLY with per-vertex colour deviation_color(distances[v], scale) and the
//! distance as the double vertex property "deviation".
//! \throw InvalidInputError when distances.size() != mesh.n_vertices(), a distance is negative or not
//!        finite, or scale is not positive and finite; IoError when the file cannot be written.
void write_deviation_ply(const std::filesystem::path& path, const SurfaceMesh& mesh, const std::vector<double>& distances,
                         double scale);

}  // namespace meshfit
