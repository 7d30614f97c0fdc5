// A layout file (meshfit-layout/1) on arbitrary bytes, read against the fixed mesh and cut, as
// `meshfit fit --layout` does. A layout that reads must write and read back to the same document.

#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "meshfit/layout/layout_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json j = nlohmann::json::parse(meshfit::fuzz::as_text(data, size), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;  // not JSON: load_layout says so before layout_from_json
  meshfit::fuzz::refuse_only_with_errors([&] {
    const meshfit::PatchLayout layout = meshfit::layout_from_json(j, meshfit::fuzz::fixed_mesh(), "fuzz");
    const nlohmann::json written = meshfit::layout_to_json(layout);
    const meshfit::PatchLayout back = meshfit::layout_from_json(written, meshfit::fuzz::fixed_mesh(), "written");
    if (meshfit::layout_to_json(back) != written) std::abort();
    (void)layout.cut();
  });
  return 0;
}
