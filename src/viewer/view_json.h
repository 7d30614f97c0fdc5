#pragma once
//! \file
//! What the viewer's routes send: the session's state as JSON for the page. Arrays of numbers
//! that can be large are base64 typed arrays (see base64.h); ids are the library's.

#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "viewer/view_session.h"

namespace meshfit::view {

//! The points as base64 float32, 3 per point.
std::string positions_b64(std::span<const Vec3> positions);
//! The mesh's triangles as base64 uint32, 3 vertex indices per face.
std::string triangles_b64(const SurfaceMesh& mesh);

//! {"hash", "vertices", "faces", "positions": b64 float32 (3 per vertex), "triangles": b64 uint32
//!  (3 per face), "bbox": {"min", "max", "diagonal"}}
nlohmann::json mesh_json(const SurfaceMesh& mesh, const std::string& hash);

//! {"hash", "tiles", "face_tile": b64 int32 (per face of the state's mesh), "colors": [[r, g, b], ...]
//!  per tile, "sites": [{"tile", "face", "reason", "corner"}]}
//! \pre state.tiles
nlohmann::json tiles_json(const ViewState& state);

//! {"hash", "corners": [{"id", "vertex", "position", "user"}], "user_corners": [{"index", "at", "corner"}],
//!  "curves": [{"id", "start", "end", "left", "right", "boundary", "length", "points": b64 float32}],
//!  "patches": [patch_json...], "cut": {"vertices", "faces", "positions", "triangles", "face_patch": b64 int32}}
//! Only live elements are listed.
nlohmann::json layout_view_json(const ViewState& state);

//! {"corner", "on_boundary", "count", "vertices": b64 uint32 (the ids of the state's mesh vertices,
//!  ascending)}: where the corner may be moved to (corner_move_region).
//! \throw InvalidInputError for an unknown corner; EditRefused as corner_move_region.
nlohmann::json corner_region_json(const ViewState& state, CornerId c);

//! {"id", "kind": "triangle"|"quad", "sides": [{"curve", "forward"}], "corners": [ids], "neighbours": [ids],
//!  "faces", "area", "color": [r, g, b]}
//! \pre `p` is a live patch of state.layout
nlohmann::json patch_json(const ViewState& state, PatchId p);

}  // namespace meshfit::view
