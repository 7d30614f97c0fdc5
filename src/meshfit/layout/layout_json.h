#pragma once
//! \file
//! The versioned JSON form of a PatchLayout ("format": "meshfit-layout/1").
//!
//! \code{.json}
//! {"format": "meshfit-layout/1",
//!  "mesh": {"hash": "<16 hex digits, mesh_hash>", "vertices": 1089, "faces": 2048},
//!  "corners": [{"id": 0, "point": {"v": 12}, "position": [x, y, z]}, {"id": 1, "alive": false},
//!              {"id": 2, "point": {"e": [40, 41], "t": 0.25}, "position": [x, y, z]}, ...],
//!  "curves": [{"id": 0, "start": 0, "end": 2, "left": 0, "right": null,
//!              "left_prev": 3, "left_next": 1, "right_prev": null, "right_next": null,
//!              "path": [{"v": 12}, {"e": [40, 41], "t": 0.25}, ..., {"v": 30}]}, ...],
//!  "patches": [{"id": 0, "sides": [[0, true], [1, false], [2, true]]}, ...],
//!  "user_corners": [[x, y, z], ...]}
//! \endcode
//! Ids are the positions in the arrays; a dead element keeps its slot as {"id": i, "alive": false}
//! (its other data is not stored). Invalid ids are null. A path point is a base-mesh vertex
//! {"v": index} or the point (1 - t) * from + t * to inside the edge {"e": [from, to], "t": t};
//! doubles are written so that they read back bitwise equal. A corner's "point" is written like a
//! path point; files written before corners could lie inside edges give {"vertex": index} instead,
//! which is still read. The wing keys may be left out when
//! writing a layout by hand: missing ones are derived from the patches' side lists.
//! "user_corners" (optional, written only when there are any) are the user's corner points the
//! layout was segmented with (PatchLayout::user_corners); readers that do not know it ignore it.

#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "meshfit/layout/patch_layout.h"

namespace meshfit {

//! The format tag written and accepted.
inline constexpr const char* layout_format = "meshfit-layout/1";

//! The JSON document of a layout (valid or not; it is written as it is).
nlohmann::json layout_to_json(const PatchLayout& layout);

//! Reads a layout of the mesh `base`. `source` names the document in messages (a file name).
//! \throw InvalidInputError naming `source` and the reason: a missing or other "format", a layout
//!        of another mesh (both hashes and sizes are given), a malformed entry or an id out of range
//!        (the entry is named, e.g. `curves[3].path[7]`), or a layout that fails `validate_layout`
//!        (every violation is listed).
PatchLayout layout_from_json(const nlohmann::json& json, std::shared_ptr<const SurfaceMesh> base, const std::string& source);

//! `layout_to_json(layout)` as text: the format first, then one line per corner, curve and patch.
std::string layout_to_text(const PatchLayout& layout);

//! Writes `layout_to_text(layout)` to `path`, whole or not at all.
//! \throw IoError when the file cannot be written.
void save_layout(const std::filesystem::path& path, const PatchLayout& layout);

//! Reads a layout file of the mesh `base`.
//! \throw IoError when the file cannot be read; InvalidInputError when it is not JSON or not a valid
//!        layout of `base` (see layout_from_json).
PatchLayout load_layout(const std::filesystem::path& path, std::shared_ptr<const SurfaceMesh> base);

}  // namespace meshfit
