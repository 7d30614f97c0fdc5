#pragma once
//! \file
//! The versioned JSON form of a fitted patch network ("format": "meshfit-network/1"): degree,
//! knots, every patch's control net and sides, and the curves' corners, so that the network and
//! its topology read back exactly (doubles in shortest round-trip form).
//!
//! \code{.json}
//! {"format": "meshfit-network/1", "generator": "meshfit 0.1.0",
//!  "degree": 3, "control_points_per_side": 8, "knots": [0, 0, 0, 0, 0.2, ..., 1, 1, 1, 1],
//!  "corners": 8,
//!  "curves": [{"id": 0, "start": 0, "end": 1}, ...],
//!  "patches": [{"sides": [[0, true], [4, false], [7, true], [3, false]],
//!               "control_points": [[x, y, z], ...]}, ...]}
//! \endcode
//! Every patch has n by n control points (n = control_points_per_side) on the same clamped knot
//! vector in u and v, listed row-major: entry i * n + j is P_ij, i along u. A network whose strips
//! have different counts (control_point_map.h) has neither "control_points_per_side" nor "knots":
//! each curve has its count, `{"id": 0, "start": 0, "end": 1, "control_points": 9}`, every knot
//! vector is clamped uniform, and a patch whose sides 0 and 1 have n_u and n_v control points has
//! n_u by n_v of them (entry i * n_v + j is P_ij; its sides 2 and 3 must have n_u and n_v). Sides are
//! [curve id, forward] counter-clockwise (fit_input.h's domain convention); a curve runs from corner
//! `start` to corner `end` (corner ids 0 .. corners - 1) and is listed once, by increasing id, ids
//! as in the topology the network was fitted on (possibly with gaps). A curve's control points are
//! those of its patches' sides, which must agree bitwise.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "meshfit/export/build_brep.h"
#include "meshfit/fit/fit_patches.h"

namespace meshfit {

inline constexpr const char* network_format = "meshfit-network/1";

struct NetworkDocument {
  //! The network with its shared unknowns rebuilt: corners first (by corner id), then each curve's
  //! interior control points (curve order), then each patch's interior ones, as fit_patches numbers them.
  PatchNetwork network;
  PatchSides sides;
};

//! \throw InvalidInputError when the patches do not share one degree and either one knot vector
//!        (the same in u and v) or clamped uniform knots, or `sides` does not match the network.
nlohmann::json network_to_json(const PatchNetwork& network, const PatchSides& sides);

//! Reads a network document; `source` names it in messages.
//! \throw InvalidInputError naming `source`, the entry (e.g. `patches[3].sides[1]`) and the reason:
//!        another or no "format", a missing or mistyped key, a knot vector invalid for the degree,
//!        a patch without n_u * n_v finite control points, opposite sides of different counts, a side naming an undeclared curve, consecutive
//!        sides that do not meet at a corner, a curve on no side or on more than two, or patches
//!        whose control points on a shared curve or corner differ.
NetworkDocument network_from_json(const nlohmann::json& json, const std::string& source);

//! Writes network_to_json as text, whole or not at all.
//! \throw As network_to_json; IoError when the file cannot be written.
void write_network_json(const std::filesystem::path& path, const PatchNetwork& network, const PatchSides& sides);

//! \throw IoError when the file cannot be read; InvalidInputError when it is not JSON or not a valid
//!        network document (see network_from_json).
NetworkDocument read_network_json(const std::filesystem::path& path);

}  // namespace meshfit
