#pragma once
//! \file
//! A triangle tessellation of a patch network's surfaces as OBJ, for viewers without B-spline support.

#include <array>
#include <filesystem>
#include <vector>

#include "meshfit/export/build_brep.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/mesh/polygon_soup.h"

namespace meshfit {

struct NetworkTessellation {
  PolygonSoup soup;                 //!< triangles, counter-clockwise seen from outside (S_u x S_v)
  std::vector<std::size_t> face_patch;  //!< per triangle, its patch
};

//! Samples every patch on a uniform (resolution + 1)^2 grid of its unit square, two triangles per
//! cell. Points on a curve are one vertex for both patches (the curve evaluated at k / resolution),
//! corners one vertex for all their patches (the corner control point), so the tessellation of a
//! closed network is a closed mesh. Vertices: corners first, then each curve's interior samples
//! (curve order), then each patch's interior samples.
//! \throw InvalidInputError when resolution < 1 or `sides` does not match the network.
NetworkTessellation tessellate_network(const PatchNetwork& network, const PatchSides& sides, int resolution);

//! Writes tessellate_network as OBJ with one group `patch_P` per patch; positions in shortest
//! round-trip form.
//! \throw As tessellate_network; IoError when the file cannot be written.
void write_network_obj(const std::filesystem::path& path, const PatchNetwork& network, const PatchSides& sides,
                       int resolution);

}  // namespace meshfit
