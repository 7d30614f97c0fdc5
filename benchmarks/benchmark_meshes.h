#pragma once
// Meshes shared by the benchmarks, built once per process; the big subdivided ones also once per
// machine (a binary PLY in the scaling cache, read back in a fraction of the subdivision time).

#include <filesystem>
#include <functional>
#include <string>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit::bench {

//! The mesh made by `make`, built on first use and kept under `key`.
const SurfaceMesh& cached(const std::string& key, const std::function<SurfaceMesh()>& make);

//! Folder of the subdivided meshes: $MESHFIT_SCALING_CACHE, else ~/.cache/meshfit/scaling.
std::filesystem::path scaling_cache_dir();

//! The dev-corpus mesh `name` (e.g. "bunny00.off") Loop-subdivided `iterations` times
//! (4^iterations times the faces); nullptr when the corpus is missing.
const SurfaceMesh* subdivided_corpus_mesh(const std::string& name, int iterations);

//! bunny00 (75k faces) Loop-subdivided: 0 → 75k, 1 → 302k, 2 → 1.2M, 3 → 4.8M faces.
const SurfaceMesh* subdivided_bunny(int iterations);

}  // namespace meshfit::bench
