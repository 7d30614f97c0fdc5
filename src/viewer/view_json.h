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

//! Which sides of the mesh's faces can be seen from outside it: "outward" when every connected
//! component is closed and its faces face away from what it encloses (positive volume), "inward"
//! when every one is closed with negative volume, otherwise "both".
std::string mesh_facing(const SurfaceMesh& mesh);

//! {"hash", "facing" (mesh_facing), "vertices", "faces", "positions": b64 float32 (3 per vertex), "triangles": b64 uint32
//!  (3 per face), "bbox": {"min", "max", "diagonal"}}
nlohmann::json mesh_json(const SurfaceMesh& mesh, const std::string& hash);

//! {"hash", "tiles_hash", "tiles", "face_tile": b64 int32 (per face of the state's mesh), "colors": [[r, g, b], ...]
//!  per tile, "sites": [{"tile", "face", "reason", "corner"}]}
//! \pre state.tiles
nlohmann::json tiles_json(const ViewState& state);

//! The layout as an array bundle (array_bundle.h), JSON:
//! {"hash": the mesh's, "tiles_hash", "corners": [{"id", "vertex", "position", "user"}],
//!  "user_corners": [{"index", "at", "corner"}],
//!  "curves": [{"id", "start", "end", "left", "right", "boundary", "length", "points": [first, count]}],
//!  "patches": [patch_json...], "cut": {"vertices", "base_vertices", "faces"}}
//! and arrays: "curve_points" (float32, 3 per point: each curve's points are `count` points from
//! point `first`), "cut_added_positions" (float32, 3 per vertex of the cut mesh past the mesh's own
//! `base_vertices`, which it shares with their indices), the cut's faces as the mesh's faces in
//! their order with those a curve splits replaced by their pieces: "cut_split_faces" (uint32, the
//! split faces of the mesh, ascending), "cut_split_ends" (uint32, per split face the end of its
//! pieces in "cut_split_triangles", uint32, 3 vertices per piece), and "cut_face_patch" (int32, per
//! cut face its patch id). Only live elements are listed.
std::string layout_view_bundle(const ViewState& state);

//! An id of the state's tiles (FNV-1a of every face's tile), so that a client can tell when to
//! reload them; empty without tiles.
std::string tiles_hash(const ViewState& state);

//! {"corner", "on_boundary", "count", "vertices": b64 uint32 (the ids of the state's mesh vertices,
//!  ascending)}: where the corner may be moved to (corner_move_region).
//! \throw InvalidInputError for an unknown corner; EditRefused as corner_move_region.
nlohmann::json corner_region_json(const ViewState& state, CornerId c);

//! {"id", "kind": "triangle"|"quad", "sides": [{"curve", "forward"}], "corners": [ids], "neighbours": [ids],
//!  "faces", "area", "color": [r, g, b]}
//! \pre `p` is a live patch of state.layout
nlohmann::json patch_json(const ViewState& state, PatchId p);

}  // namespace meshfit::view
