#pragma once
//! \file
//! What the harnesses share: the fixed mesh and layout the layout, edit-script and API harnesses
//! work on, and the rule for what a harness may see thrown.

#include <cstdint>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string_view>

#include "meshfit/core/error.h"
#include "meshfit/layout/patch_layout.h"

namespace meshfit::fuzz {

//! The bytes libFuzzer hands over, as text.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

//! Runs `f`; a meshfit::Error (the documented refusal of bad input) is the expected outcome of most
//! inputs. Anything else escaping is a finding: the process aborts, so libFuzzer keeps the input.
template <class F>
void refuse_only_with_errors(F&& f) {
  try {
    f();
  } catch (const InternalError&) {
    std::abort();  // a broken invariant is a bug, even though it is a meshfit::Error
  } catch (const Error&) {
  }
}

//! The mesh the layout, edit-script and API harnesses use: the level-3 icosphere (1280 faces).
std::shared_ptr<const SurfaceMesh> fixed_mesh();

//! The default segmentation of fixed_mesh().
const PatchLayout& fixed_layout();

}  // namespace meshfit::fuzz
