#pragma once
//! \file
//! The front door of every command: an input name to a checked SurfaceMesh.

#include <string>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/read_mesh.h"

namespace meshfit {

struct LoadOptions {
  ReadOptions read;
  BuildOptions build;
};

struct LoadedMesh {
  std::string source;            //!< the input as given
  MeshFormat format = MeshFormat::generated;
  std::size_t soup_vertices = 0;  //!< as the file said
  std::size_t soup_faces = 0;
  BuildResult build;              //!< mesh, problems, origins
  double read_seconds = 0, build_seconds = 0;          //!< wall time
  double read_cpu_seconds = 0, build_cpu_seconds = 0;  //!< process CPU time (std::clock)
};

//! Reads `input` (a mesh file, or "shape:NAME" for a built-in shape) and builds the mesh.
//! Does not throw for an unusable mesh: check `build.usable()`.
//! \throw IoError, InvalidInputError when the input cannot be read at all.
LoadedMesh load_mesh(const std::string& input, const LoadOptions& options = {});

//! load_mesh, then throw when the mesh is not usable (message names the input and every problem).
//! \throw IoError, InvalidInputError, TopologyError.
LoadedMesh load_mesh_or_throw(const std::string& input, const LoadOptions& options = {});

}  // namespace meshfit
