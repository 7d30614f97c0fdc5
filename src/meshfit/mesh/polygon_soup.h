#pragma once
//! \file
//! PolygonSoup: positions and faces exactly as a file gave them, before any check or repair.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "meshfit/core/types.h"

namespace meshfit {

//! The file format a soup came from.
enum class MeshFormat { obj, off, ply_ascii, ply_binary_le, ply_binary_be, stl_ascii, stl_binary, generated };

//! Name of a format for messages ("OBJ", "binary STL", ...).
const char* format_name(MeshFormat format);

//! Polygons of any size over a list of positions, as read. Nothing is dropped or merged here:
//! indices may be out of range, faces may repeat vertices; the mesh builder checks all of it.
//! Invariant: `face_offsets.size() == n_faces() + 1`, `face_offsets.front() == 0`,
//! `face_offsets.back() == face_indices.size()`, `face_lines.size() == n_faces()`.
struct PolygonSoup {
  std::string source;  //!< file name or "shape:NAME"; used in every message
  MeshFormat format = MeshFormat::generated;
  std::vector<Vec3> positions;                   //!< #V positions
  std::vector<std::uint64_t> face_offsets{0};    //!< #F+1 offsets into face_indices
  std::vector<std::int64_t> face_indices;        //!< 0-based vertex indices as in the file
  std::vector<std::uint64_t> face_lines;         //!< 1-based line of each face in a text file, 0 for binary
  //! The format stores every face with its own vertices (STL), so coincident positions
  //! are the same vertex and the builder merges them.
  bool merge_coincident_vertices = false;

  std::size_t n_faces() const { return face_offsets.size() - 1; }
  std::size_t n_vertices() const { return positions.size(); }
  std::span<const std::int64_t> face(std::size_t f) const {
    return {face_indices.data() + face_offsets[f], face_indices.data() + face_offsets[f + 1]};
  }
  //! Appends a face; `line` is 0 for binary formats.
  void add_face(std::span<const std::int64_t> indices, std::uint64_t line = 0);
  //! "face 12 (line 30)" or "face 12" for messages; the face index is 0-based as in the file.
  std::string where(std::size_t f) const;
};

}  // namespace meshfit
