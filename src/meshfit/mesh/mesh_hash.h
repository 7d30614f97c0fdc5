#pragma once
//! \file
//! A fingerprint of a mesh, so that files derived from a mesh (layouts) can refuse another mesh.

#include <cstdint>
#include <string>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

//! 64-bit FNV-1a over the vertex count, the face count, the exact bytes of every position
//! (little-endian IEEE doubles) and every triangle's vertex indices (little-endian int32).
//! Meshes with the same vertices (bitwise) and triangles (same order) get the same hash on every platform.
std::uint64_t mesh_hash_value(const SurfaceMesh& mesh);

//! `mesh_hash_value` as 16 lowercase hex digits.
std::string mesh_hash(const SurfaceMesh& mesh);

}  // namespace meshfit
