#pragma once
//! \file
//! Writing triangle/polygon meshes: OBJ, OFF, PLY (ASCII or binary), STL (ASCII or binary).
//! Files are written whole or not at all (temporary file + rename).

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "meshfit/mesh/polygon_soup.h"

namespace meshfit {

//! Extra per-element data. Written to PLY only (as properties); other formats ignore it.
struct MeshAttributes {
  std::vector<std::array<std::uint8_t, 3>> vertex_colors;  //!< empty or #V
  std::vector<std::array<std::uint8_t, 3>> face_colors;    //!< empty or #F
  std::vector<std::pair<std::string, std::vector<std::int32_t>>> face_ints;  //!< name, #F values
  std::vector<std::pair<std::string, std::vector<double>>> vertex_doubles;   //!< name, #V values
};

struct WriteOptions {
  std::optional<MeshFormat> format;  //!< by default from the extension (.ply and .stl: binary)
};

//! Writes the soup's faces and positions. Indices must be in range.
//! \throw IoError when the file cannot be written; InvalidInputError for an unknown extension.
void write_mesh(const std::filesystem::path& path, const PolygonSoup& soup, const WriteOptions& options = {},
                const MeshAttributes& attributes = {});

//! Writes polylines as an OBJ file of `v` and `l` statements, one `l` per polyline (with an
//! `o NAME` line before it when names are given), e.g. the curves of a patch layout.
//! \throw IoError when the file cannot be written.
void write_polylines_obj(const std::filesystem::path& path, const std::vector<std::vector<Vec3>>& polylines,
                         const std::vector<std::string>& names = {});

}  // namespace meshfit
