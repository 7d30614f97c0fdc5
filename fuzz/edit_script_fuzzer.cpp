// An edit script (meshfit-edits/1) on arbitrary bytes, parsed and applied to the fixed layout, as
// `meshfit fit --edits` / `meshfit edit` do. A script that parses must write and parse back to the
// same edits; a script that fails must leave the layout as it was.

#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/layout_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  meshfit::fuzz::refuse_only_with_errors([&] {
    const meshfit::EditScript script = meshfit::parse_edit_script_text(meshfit::fuzz::as_text(data, size), "fuzz");
    const nlohmann::json written = meshfit::edit_script_to_json(script);
    if (meshfit::edit_script_to_json(meshfit::parse_edit_script(written, "written")) != written) std::abort();
    meshfit::PatchLayout layout = meshfit::fuzz::fixed_layout();
    try {
      (void)meshfit::apply_edit_script(layout, script);
    } catch (const meshfit::EditScriptError&) {
      // All or nothing: the layout is the one before the script.
      if (meshfit::layout_to_json(layout) != meshfit::layout_to_json(meshfit::fuzz::fixed_layout())) std::abort();
      throw;
    }
  });
  return 0;
}
