#pragma once
//! \file
//! Exporting a fitted patch network to files chosen by extension: the entry point for `meshfit fit -o`.

#include <filesystem>
#include <functional>
#include <vector>

#include "meshfit/export/brep_shape.h"
#include "meshfit/export/build_brep.h"
#include "meshfit/export/write_cad.h"
#include "meshfit/fit/fit_patches.h"

namespace meshfit {

enum class ExportFormat {
  step,  //!< .step, .stp: STEP AP214 (write_step)
  iges,  //!< .iges, .igs: IGES faces (write_iges)
  obj,   //!< .obj: tessellation (write_network_obj)
  json,  //!< .json: meshfit-network/1 (write_network_json)
};

//! The format of an output path by its extension (any case).
//! \throw InvalidInputError naming the path for another extension, listing the known ones.
ExportFormat export_format(const std::filesystem::path& path);

struct ExportOptions {
  CadWriteOptions cad{};
  //! OBJ: segments per patch side of the tessellation.
  int obj_resolution = 16;
  //! When set, called from the calling thread with the fraction in [0, 1] of the export done,
  //! never decreasing, last with 1, in steps (from their times on 342 patches): 0.05 when the
  //! B-rep is built (milliseconds), 0.6 when it is checked (summarize_shape: most of the time),
  //! then the outputs in equal shares, each counted when written. It does not change the result.
  std::function<void(double)> progress{};
};

//! Builds the network's B-rep (build_brep), checks it, and writes every output in order.
//! All paths are checked (extension, no path twice) before anything is built or written; the shape
//! is checked with BRepCheck_Analyzer before any file is written. Each file is written whole or not
//! at all; when one fails, the outputs this call already wrote are removed too.
//! Returns the summary of the shape that was written.
//! \throw InvalidInputError for an unknown extension, a repeated path or a network that does not
//!        match `sides`; TopologyError when the shape fails the check (with the analyzer's
//!        findings); IoError naming the path that cannot be written.
ShapeSummary export_network(const std::vector<std::filesystem::path>& outputs, const PatchNetwork& network,
                            const PatchSides& sides, const ExportOptions& options = {});

}  // namespace meshfit
