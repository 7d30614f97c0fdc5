// `meshfit edit` and `meshfit segment --edits`: a script applied through the command equals the
// library's result; usage errors (2) and invalid edits (3) write nothing.

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "layout_test_util.h"
#include "meshfit/layout/edit_curve.h"
#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/load_mesh.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

std::shared_ptr<const SurfaceMesh> icosphere_mesh() {
  return std::make_shared<const SurfaceMesh>(load_mesh_or_throw("shape:icosphere").build.mesh);
}

// An interior curve of the layout and a point of its path near its middle: re-routing the curve
// through that point is a valid edit.
std::pair<CurveId, Vec3> a_valid_reroute(const PatchLayout& l) {
  for (std::size_t k = 0; k < l.curves().size(); ++k) {
    const Curve& c = l.curves()[k];
    if (c.alive && !c.on_mesh_boundary() && c.path.size() > 4) return {CurveId(k), c.path[c.path.size() / 2].position(l.base())};
  }
  return {CurveId(), Vec3::Zero()};
}

std::string script_text(CurveId k, const Vec3& p) {
  EditScript s;
  s.edits = {RerouteCurveEdit{k, p}};
  return edit_script_to_json(s).dump();
}

class EditCommand : public testing::Test {
 protected:
  void SetUp() override {
    const auto r = test::run_cli({"segment", "shape:icosphere", "-o", (dir_ / "layout.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    mesh_ = icosphere_mesh();
    layout_ = load_layout(dir_ / "layout.json", mesh_);
  }
  test::TempDir dir_;
  std::shared_ptr<const SurfaceMesh> mesh_;
  PatchLayout layout_;
};

TEST_F(EditCommand, applies_the_script_like_the_library) {
  const auto [k, p] = a_valid_reroute(layout_);
  ASSERT_TRUE(k.valid());
  test::write_file(dir_ / "edits.json", script_text(k, p));
  const auto r = test::run_cli({"edit", (dir_ / "layout.json").string(), "--mesh", "shape:icosphere", "--ops", (dir_ / "edits.json").string(),
                                "-o", (dir_ / "new.json").string(), "--report", (dir_ / "report.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  PatchLayout expected = layout_;
  reroute_curve(expected, k, p);
  test::expect_same_layout(load_layout(dir_ / "new.json", mesh_), expected);
  const auto report = nlohmann::json::parse(test::read_file(dir_ / "report.json"));
  EXPECT_TRUE(report["valid"].get<bool>());
  EXPECT_EQ(report["applied"], 1);
  EXPECT_FALSE(report["mesh_changed"].get<bool>());
}

TEST_F(EditCommand, an_invalid_edit_is_exit_3_with_its_index_and_nothing_written) {
  const auto [k, p] = a_valid_reroute(layout_);
  nlohmann::json script = nlohmann::json::parse(script_text(k, p));
  script["edits"].push_back({{"op", "move_corner"}, {"corner", 999}, {"to", {1, 0, 0}}});
  test::write_file(dir_ / "edits.json", script.dump());
  const auto r = test::run_cli({"edit", (dir_ / "layout.json").string(), "--mesh", "shape:icosphere", "--ops", (dir_ / "edits.json").string(),
                                "-o", (dir_ / "new.json").string(), "--report", (dir_ / "report.json").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("edit 1 (move_corner): there is no corner 999"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "new.json"));
  const auto report = nlohmann::json::parse(test::read_file(dir_ / "report.json"));
  EXPECT_FALSE(report["valid"].get<bool>());
  EXPECT_EQ(report["failed"]["index"], 1);
}

TEST_F(EditCommand, malformed_scripts_and_other_meshes_are_exit_3) {
  test::write_file(dir_ / "bad.json", R"({"format": "meshfit-edits/1", "edits": [{"op": "move_corner", "corner": "x", "to": [0, 0, 0]}]})");
  auto r = test::run_cli({"edit", (dir_ / "layout.json").string(), "--mesh", "shape:icosphere", "--ops", (dir_ / "bad.json").string(), "-o",
                          (dir_ / "new.json").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("edit 0 (move_corner): \"corner\" must be a corner id"), std::string::npos) << r.err;
  test::write_file(dir_ / "ok.json", R"({"format": "meshfit-edits/1", "edits": []})");
  r = test::run_cli({"edit", (dir_ / "layout.json").string(), "--mesh", "shape:torus", "--ops", (dir_ / "ok.json").string(), "-o",
                     (dir_ / "new.json").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("belongs to another mesh"), std::string::npos) << r.err;
  r = test::run_cli({"edit", (dir_ / "layout.json").string(), "--mesh", "shape:icosphere", "--ops", (dir_ / "none.json").string(), "-o",
                     (dir_ / "new.json").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "new.json"));
}

TEST_F(EditCommand, usage_errors_are_exit_2) {
  const auto r = test::run_cli({"edit", (dir_ / "layout.json").string(), "--mesh", "shape:icosphere", "-o", (dir_ / "new.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--ops"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "new.json"));
}

TEST_F(EditCommand, segment_with_edits_equals_segment_then_edit) {
  const auto [k, p] = a_valid_reroute(layout_);
  test::write_file(dir_ / "edits.json", script_text(k, p));
  const auto r = test::run_cli({"segment", "shape:icosphere", "--edits", (dir_ / "edits.json").string(), "-o", (dir_ / "edited.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  PatchLayout expected = layout_;
  reroute_curve(expected, k, p);
  test::expect_same_layout(load_layout(dir_ / "edited.json", mesh_), expected);
  // A failing script: exit 3 and no layout.
  test::write_file(dir_ / "bad.json", R"({"format": "meshfit-edits/1", "edits": [{"op": "merge", "patches": [0, 0]}]})");
  const auto bad = test::run_cli({"segment", "shape:icosphere", "--edits", (dir_ / "bad.json").string(), "-o", (dir_ / "x.json").string()});
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("edit 0 (merge)"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.json"));
}

TEST_F(EditCommand, segmenting_again_uses_the_options_of_segment_and_fit) {
  // Given an add_corner script (it segments again, with the size corners segment uses by default)
  const Vec3 at = mesh_->position(Vertex(3));
  test::write_file(dir_ / "add.json", R"({"format": "meshfit-edits/1", "edits": [{"op": "add_corner", "at": [)" + std::to_string(at.x()) +
                                          ", " + std::to_string(at.y()) + ", " + std::to_string(at.z()) + "]}]}");
  // When it is applied by segment --edits and by edit on segment's layout
  const auto a = test::run_cli({"segment", "shape:icosphere", "--edits", (dir_ / "add.json").string(), "-o", (dir_ / "a.json").string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = test::run_cli({"edit", (dir_ / "layout.json").string(), "--mesh", "shape:icosphere", "--ops", (dir_ / "add.json").string(),
                                "-o", (dir_ / "b.json").string()});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // Then both give the same layout, with the user corner
  EXPECT_EQ(test::read_file(dir_ / "a.json"), test::read_file(dir_ / "b.json"));
  EXPECT_EQ(load_layout(dir_ / "b.json", mesh_).user_corners.size(), 1u);
}

}  // namespace
}  // namespace meshfit
