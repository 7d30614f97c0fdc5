// JSON inputs (edit scripts, layout files, corner files) holding a number beyond a double's range
// are refused as invalid JSON naming the file, like any other text that is not JSON. Found by the
// edit_script fuzz harness (fuzz/): nlohmann's parser reports such a number as out_of_range, not as
// a parse error.

#include <gtest/gtest.h>

#include "meshfit/core/json_file.h"
#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/segmentation/corners.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

// What an InvalidInputError from `f` says; fails the test when `f` throws something else or nothing.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidInputError";
  return "";
}

TEST(JsonInputOverflow, edit_script_with_a_coordinate_past_a_double_is_not_valid_json) {
  // The fuzzer's input, as it found it (a mutated seed: one exponent grew to E923317984983).
  const std::string text =
      "{\n \"edits\": [\n  {\n   \"corner\": 0,\n   \"op\": \"move_corner\",\n   \"to\": [\n    0.6281E923317984983,\n"
      "    -0.6365559614878287,\n    -0.3548590709701968\n  : ]\n  }\n ],\n \"format\": \"meshfit-edits/1\"\n}";
  const std::string what = refusal([&] { parse_edit_script_text(text, "EDITS.json"); });
  EXPECT_NE(what.find("EDITS.json: not valid JSON"), std::string::npos) << what;
  EXPECT_NE(what.find("numbers must be finite doubles"), std::string::npos) << what;
  const std::string short_one = refusal([&] { parse_edit_script_text(R"({"format": "meshfit-edits/1", "edits": [1e999]})", "E.json"); });
  EXPECT_NE(short_one.find("E.json: not valid JSON"), std::string::npos) << short_one;
}

TEST(JsonInputOverflow, layout_file_with_a_number_past_a_double_is_not_valid_json) {
  const auto mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(shapes::icosphere(1)).mesh);
  test::TempDir dir;
  test::write_file(dir / "layout.json", R"({"format": "meshfit-layout/1", "corners": [{"id": 0, "point": {"v": 0}, "position": [-1e999, 0, 0]}]})");
  const std::string what = refusal([&] { load_layout(dir / "layout.json", mesh); });
  EXPECT_NE(what.find((dir / "layout.json").string() + ": not valid JSON"), std::string::npos) << what;
}

TEST(JsonInputOverflow, corner_file_with_a_number_past_a_double_is_not_valid_json) {
  const std::string what = refusal([&] { parse_corner_points("[[1e999, 0, 0]]", "corners.json"); });
  EXPECT_NE(what.find("corners.json: not valid JSON"), std::string::npos) << what;
  EXPECT_NE(refusal([&] { parse_corner_points(R"({"corners": [[0, 0, 1E400]]})", "c.json"); }).find("finite doubles"), std::string::npos);
}

TEST(JsonInputOverflow, parse_json_text_names_the_source) {
  EXPECT_EQ(parse_json_text("[1.5e308]", "x")[0].get<double>(), 1.5e308);
  EXPECT_NE(refusal([] { parse_json_text("{", "doc.json"); }).find("doc.json: not valid JSON ("), std::string::npos);
}

}  // namespace
}  // namespace meshfit
