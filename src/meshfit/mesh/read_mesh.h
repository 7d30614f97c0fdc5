#pragma once
//! \file
//! Reading OBJ, OFF, PLY (ASCII and binary) and STL (ASCII and binary) into a PolygonSoup.

#include <filesystem>
#include <optional>
#include <string_view>

#include "meshfit/mesh/polygon_soup.h"

namespace meshfit {

struct ReadOptions {
  //! Format to assume; by default from the extension (.obj .off .ply .stl, any case),
  //! and from the content when the extension is unknown.
  std::optional<MeshFormat> format;
};

//! Reads a mesh file as it is: every face the file holds becomes a soup face, in file order.
//! Never allocates more than the file size can justify, whatever a header claims.
//! \throw IoError when the file is missing, a directory, or unreadable.
//! \throw InvalidInputError when the content is malformed: the message names the file,
//!        the problem and the line (text) or record/byte offset (binary).
PolygonSoup read_mesh(const std::filesystem::path& path, const ReadOptions& options = {});

//! Same on a buffer already in memory; `source` names it in messages.
//! \throw InvalidInputError as read_mesh.
PolygonSoup read_mesh_buffer(std::string_view data, MeshFormat format, std::string source);

//! Format from a file name's extension, or nothing when it is not one of ours.
std::optional<MeshFormat> format_from_extension(const std::filesystem::path& path);

}  // namespace meshfit
