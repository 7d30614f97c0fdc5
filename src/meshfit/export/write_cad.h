#pragma once
//! \file
//! Writing a BrepShape as STEP (AP214) or IGES (B-rep entities) with OpenCASCADE, whole or not
//! at all (temporary file beside the target, then rename), with OpenCASCADE's console output off.

#include <filesystem>
#include <string>
#include <string_view>

#include "meshfit/export/brep_shape.h"

namespace meshfit {

//! Length unit declared in a STEP or IGES file. The geometry is written as is (a mesh has no
//! unit): a coordinate 1.0 reads as 1 mm, 1 m, ... as declared.
enum class LengthUnit { mm, cm, m, inch, foot };

//! "mm", "cm", "m", "in", "ft".
//! \throw InvalidInputError for another name, listing these.
LengthUnit parse_length_unit(std::string_view name);
const char* length_unit_name(LengthUnit unit);

//! "meshfit VERSION": the originating system named in written files.
const char* generator_name();

struct CadWriteOptions {
  //! STEP: the product's name; IGES: the global section's product id.
  std::string product_name = "meshfit";
  LengthUnit units = LengthUnit::mm;
};

//! Writes `shape` as STEP AP214 (solids as manifold solid B-reps, open shells as shell-based
//! surface models). The header names meshfit and its version as the originating system.
//! \throw IoError naming the path when it cannot be written; InternalError when the translator
//!        refuses the shape. Nothing is left at `path` (or beside it) on failure.
void write_step(const std::filesystem::path& path, const BrepShape& shape, const CadWriteOptions& options = {});

//! Writes `shape` as IGES 5.3 in B-rep mode: solids as manifold solid B-rep objects (entity 186),
//! their shells (514) of faces (510) on B-spline surfaces (128) bounded by loops (508) of shared
//! edges (504) and vertices (502), so that the faces' common edges are one entity and a closed
//! network reads back as a closed shell with no free edges, as its STEP does. The global section
//! names meshfit and its version as the sending system.
//! \throw As write_step.
void write_iges(const std::filesystem::path& path, const BrepShape& shape, const CadWriteOptions& options = {});

}  // namespace meshfit
