#pragma once
// Meshes shared by the benchmarks, built once per process.

#include <functional>
#include <string>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit::bench {

//! The mesh made by `make`, built on first use and kept under `key`.
const SurfaceMesh& cached(const std::string& key, const std::function<SurfaceMesh()>& make);

//! bunny00 from the dev corpus, Loop-subdivided `iterations` times (75k faces × 4^iterations);
//! nullptr when the corpus is missing.
const SurfaceMesh* subdivided_bunny(int iterations);

}  // namespace meshfit::bench
