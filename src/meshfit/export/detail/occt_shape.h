#pragma once
// OpenCASCADE side of BrepShape, for the export module's own sources only.

#include <mutex>

#include <TopoDS_Shape.hxx>

#include "meshfit/export/brep_shape.h"
#include "meshfit/export/write_cad.h"

namespace meshfit {

struct BrepShape::Impl {
  TopoDS_Shape shape;
};

namespace detail {

BrepShape wrap_shape(TopoDS_Shape shape);

//! Removes every printer of OpenCASCADE's default messenger (once per process), so that its
//! algorithms and the STEP/IGES translators print nothing.
void silence_occt();

//! OpenCASCADE's data exchange uses process-wide parameters (Interface_Static): hold this lock
//! while setting them and translating.
std::mutex& data_exchange_mutex();

//! The unit's name for the STEP translator's parameters (write.step.unit, xstep.cascade.unit).
const char* step_unit_name(LengthUnit unit);

}  // namespace detail
}  // namespace meshfit
