#pragma once
//! \file
//! Triangulation of one planar-ish polygon by ear clipping in its best-fit plane.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "meshfit/core/types.h"

namespace meshfit {

//! Appends to `out` the triangles (as vertex indices, same orientation as the polygon) of the
//! polygon `polygon` (indices into `positions`, at least 3, no repeats). Ear clipping in the plane
//! of the Newell normal; falls back to a fan when the projection is degenerate.
//! Always gives polygon.size() - 2 triangles.
void triangulate_polygon(std::span<const Vec3> positions, std::span<const std::int64_t> polygon,
                         std::vector<std::array<std::int32_t, 3>>& out);

}  // namespace meshfit
