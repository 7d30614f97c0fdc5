#include "meshfit/layout/edit_script.h"

#include <functional>

#include <gtest/gtest.h>

#include "edit_test_util.h"
#include "support/test_support.h"
#include "meshfit/layout/edit_corner.h"
#include "meshfit/layout/edit_curve.h"
#include "meshfit/layout/edit_user_corners.h"
#include "meshfit/layout/merge_patches.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/split_patch.h"

namespace meshfit {
namespace {

// The curve between two corners.
CurveId curve_between(const PatchLayout& l, CornerId a, CornerId b) {
  for (std::size_t k = 0; k < l.curves().size(); ++k) {
    const Curve& c = l.curves()[k];
    if (c.alive && ((c.start == a && c.end == b) || (c.start == b && c.end == a))) return CurveId(k);
  }
  return CurveId();
}

std::string parse_error(const std::string& text) {
  try {
    parse_edit_script_text(text, "EDITS.json");
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(EditScript, applying_a_script_equals_applying_the_operations) {
  const PatchLayout start = test::four_quads(8);
  const CurveId left = curve_between(start, CornerId(8), CornerId(7)), down = curve_between(start, CornerId(8), CornerId(1));
  // Given the same edits as library calls and as a script that went through JSON text
  PatchLayout by_library = start;
  move_corner(by_library, CornerId(8), Vec3(0.63, 0.37, 0));
  reroute_curve(by_library, left, Vec3(0.3, 0.45, 0));
  replace_segment(by_library, down, Vec3(0.6, 0.3, 0), Vec3(0.5, 0.05, 0), {Vec3(0.7, 0.15, 0)});
  EditScript script;
  script.edits = {MoveCornerEdit{CornerId(8), Vec3(0.63, 0.37, 0)}, RerouteCurveEdit{left, Vec3(0.3, 0.45, 0)},
                  ReplaceSegmentEdit{down, Vec3(0.6, 0.3, 0), Vec3(0.5, 0.05, 0), {Vec3(0.7, 0.15, 0)}}};
  const EditScript read = parse_edit_script_text(edit_script_to_json(script).dump(), "mem");
  ASSERT_EQ(read.edits.size(), 3u);
  PatchLayout by_script = start;
  const EditScriptReport report = apply_edit_script(by_script, read);
  // Then the layouts are the same
  EXPECT_EQ(report.applied, 3u);
  EXPECT_FALSE(report.mesh_changed);
  test::expect_same_layout(by_script, by_library);
  test::expect_valid_cover(by_script);
}

TEST(EditScript, round_trip_on_a_segmented_mesh) {
  const auto mesh = test::make_mesh(shapes::icosphere(3));
  const PatchLayout segmented = segment_layout(mesh).rough.layout;
  // Move corner 0 to a neighbouring vertex, and add a user corner.
  const Vertex v = test::corner_vertex(segmented, CornerId(0));
  const Vertex w = mesh->to_vertex(mesh->vertex_halfedge(v));
  const Vec3 to = mesh->position(w), at = mesh->centroid(Face(100));
  PatchLayout by_library = segmented;
  move_corner(by_library, CornerId(0), to);
  add_user_corner(by_library, at);
  const EditScript script = parse_edit_script_text(R"({"format": "meshfit-edits/1", "comment": "a session", "edits": [
      {"op": "move_corner", "corner": 0, "to": )" + nlohmann::json({to.x(), to.y(), to.z()}).dump() + R"(},
      {"op": "add_corner", "at": )" + nlohmann::json({at.x(), at.y(), at.z()}).dump() + R"(, "comment": "here"}]})",
                                                   "session.json");
  PatchLayout by_script = segmented;
  apply_edit_script(by_script, script);
  test::expect_same_layout(by_script, by_library);
  EXPECT_EQ(by_script.user_corners.size(), 1u);
  test::expect_valid_cover(by_script);
}

TEST(EditScript, stops_at_the_first_failing_edit_and_leaves_the_layout_as_before) {
  PatchLayout l = test::four_quads(8);
  const PatchLayout before = l;
  const EditScript script = parse_edit_script_text(R"({"format": "meshfit-edits/1", "edits": [
      {"op": "move_corner", "corner": 8, "to": [0.63, 0.37, 0]},
      {"op": "reroute_curve", "curve": 0, "through": [0.3, 0.3, 0]},
      {"op": "move_corner", "corner": 8, "to": [0.5, 0.5, 0]}]})",
                                                   "EDITS.json");
  try {
    apply_edit_script(l, script);
    FAIL() << "not refused";
  } catch (const EditScriptError& e) {
    EXPECT_EQ(e.index(), 1u);
    EXPECT_EQ(e.operation(), "reroute_curve");
    EXPECT_NE(std::string(e.what()).find("EDITS.json: edit 1 (reroute_curve): curve 0 lies on the mesh boundary"),
              std::string::npos)
        << e.what();
  }
  test::expect_same_layout(l, before);
  // Unknown ids name the edit too.
  const EditScript bad_id = parse_edit_script_text(R"({"format": "meshfit-edits/1", "edits": [{"op": "reroute_curve", "curve": 99, "through": [0, 0, 0]}]})", "E.json");
  try {
    apply_edit_script(l, bad_id);
    FAIL();
  } catch (const EditScriptError& e) {
    EXPECT_NE(std::string(e.what()).find("E.json: edit 0 (reroute_curve): there is no curve 99"), std::string::npos) << e.what();
  }
  test::expect_same_layout(l, before);
}

TEST(EditScript, quadrangulate_walks_left_over_triangles_unless_walk_is_false) {
  // Given two triangles with a quad between them, the script's quadrangulate does what the
  // library's does with and without walks, and "walk": false round-trips.
  const EditScript script = parse_edit_script_text(R"({"format": "meshfit-edits/1", "edits": [
      {"op": "quadrangulate"}, {"op": "quadrangulate", "walk": false}]})", "E.json");
  ASSERT_EQ(script.edits.size(), 2u);
  EXPECT_TRUE(std::get<QuadrangulateEdit>(script.edits[0]).walk);
  EXPECT_FALSE(std::get<QuadrangulateEdit>(script.edits[1]).walk);
  EXPECT_EQ(edit_script_to_json(parse_edit_script(edit_script_to_json(script), "again")), edit_script_to_json(script));
  for (const bool walk : {true, false}) {
    SCOPED_TRACE(walk);
    PatchLayout by_script = test::triangles_either_side_of_a_quad(12), by_library = by_script;
    EditScript one;
    one.source = "E.json";
    one.edits = {script.edits[walk ? 0 : 1]};
    apply_edit_script(by_script, one);
    QuadrangulateOptions o;
    o.walk_triangles = walk;
    const QuadrangulateReport r = quadrangulate(by_library, o);
    EXPECT_EQ(r.triangles_walked, walk ? 2u : 0u);
    test::expect_same_layout(by_script, by_library);
  }
  EXPECT_THROW(parse_edit_script_text(R"({"format": "meshfit-edits/1", "edits": [{"op": "quadrangulate", "walk": 1}]})", "E.json"),
               InvalidInputError);
}

TEST(EditScript, merge_split_and_quadrangulate_do_what_the_library_does) {
  const EditScript script = parse_edit_script_text(R"({"format": "meshfit-edits/1", "edits": [
      {"op": "merge", "patches": [0, 1]}, {"op": "split", "patch": 0, "from": [0.5, 0, 0], "to": [0.5, 0.5, 0]}, {"op": "quadrangulate"}]})",
                                                   "E.json");
  ASSERT_EQ(script.edits.size(), 3u);
  EXPECT_EQ(std::get<MergeEdit>(script.edits[0]).b, PatchId(1));
  EXPECT_EQ(std::get<SplitEdit>(script.edits[1]).to, Vec3(0.5, 0.5, 0));
  EXPECT_EQ(edit_script_to_json(parse_edit_script(edit_script_to_json(script), "again")), edit_script_to_json(script));
  const std::vector<std::function<void(PatchLayout&)>> library = {
      [](PatchLayout& l) { merge_triangles(l, PatchId(0), PatchId(1)); },
      [](PatchLayout& l) { split_patch(l, PatchId(0), Vec3(0.5, 0, 0), Vec3(0.5, 0.5, 0)); },
      [](PatchLayout& l) { quadrangulate(l); }};
  for (std::size_t i = 0; i < 3; ++i) {
    PatchLayout by_script = test::two_triangles(8), by_library = test::two_triangles(8);
    EditScript one;
    one.source = "E.json";
    one.edits = {script.edits[i]};
    apply_edit_script(by_script, one);
    library[i](by_library);
    test::expect_same_layout(by_script, by_library);
    EXPECT_TRUE(validate_layout(by_script).empty());
  }
  // A refused merge (two quads) names the edit and leaves the layout as it was.
  PatchLayout quads = test::four_quads(8);
  const PatchLayout before = quads;
  EditScript bad;
  bad.source = "E.json";
  bad.edits = {script.edits[0]};
  try {
    apply_edit_script(quads, bad);
    FAIL();
  } catch (const EditScriptError& e) {
    EXPECT_NE(std::string(e.what()).find("E.json: edit 0 (merge)"), std::string::npos) << e.what();
  }
  test::expect_same_layout(quads, before);
}

TEST(EditScript, malformed_scripts_give_clear_errors) {
  const std::string head = R"({"format": "meshfit-edits/1", "edits": [)";
  EXPECT_NE(parse_error("{\"format\": ").find("EDITS.json: not valid JSON"), std::string::npos);
  EXPECT_NE(parse_error(R"({"edits": []})").find("EDITS.json: no \"format\" key"), std::string::npos);
  EXPECT_NE(parse_error(R"({"format": "meshfit-edits/2", "edits": []})").find("is not a format this version reads"), std::string::npos);
  EXPECT_NE(parse_error(R"({"format": "meshfit-edits/1"})").find("missing \"edits\""), std::string::npos);
  EXPECT_NE(parse_error(R"({"format": "meshfit-edits/1", "edits": {}})").find("\"edits\" must be a list"), std::string::npos);
  EXPECT_NE(parse_error(R"({"format": "meshfit-edits/1", "edits": [], "extra": 1})").find("unknown key \"extra\""), std::string::npos);
  EXPECT_NE(parse_error(head + R"({"op": "twist"}]})").find("EDITS.json: edit 0 (twist): unknown op \"twist\""), std::string::npos);
  EXPECT_NE(parse_error(head + R"({"corner": 1}]})").find("edit 0: missing \"op\""), std::string::npos);
  // A NUL in a name is shown escaped: the message is not cut short where it is read as a C string.
  const std::string nul = parse_error(head + R"({"op": "tw\u0000ist", "x\u0000": 1}]})");
  EXPECT_EQ(nul.find('\0'), std::string::npos);
  EXPECT_NE(std::string(nul.c_str()).find(R"(edit 0 (tw\u0000ist): unknown op "tw\u0000ist" (known: move_corner)"), std::string::npos) << nul;
  EXPECT_NE(parse_error(head + R"(7]})").find("edit 0: expected an object"), std::string::npos);
  const std::string ok = R"({"op": "quadrangulate"}, )";
  EXPECT_NE(parse_error(head + ok + ok + ok + R"({"op": "move_corner", "corner": "3", "to": [0, 0, 0]}]})")
                .find("EDITS.json: edit 3 (move_corner): \"corner\" must be a corner id (an integer), found a string"),
            std::string::npos)
      << parse_error(head + ok + ok + ok + R"({"op": "move_corner", "corner": "3", "to": [0, 0, 0]}]})");
  EXPECT_NE(parse_error(head + R"({"op": "move_corner", "corner": -1, "to": [0, 0, 0]}]})").find("is not a corner id"), std::string::npos);
  EXPECT_NE(parse_error(head + R"({"op": "move_corner", "corner": 1.5, "to": [0, 0, 0]}]})").find("found a number with a fraction"),
            std::string::npos);
  EXPECT_NE(parse_error(head + R"({"op": "move_corner", "to": [0, 0, 0]}]})").find("edit 0 (move_corner): missing \"corner\""), std::string::npos);
  EXPECT_NE(parse_error(head + R"({"op": "move_corner", "corner": 1, "to": [0, 0]}]})").find("\"to\" must be a position [x, y, z]"),
            std::string::npos);
  EXPECT_NE(parse_error(head + R"({"op": "reroute_curve", "curve": 1, "through": [0, "a", 0]}]})").find("\"through\"[1] must be a number"),
            std::string::npos);
  EXPECT_NE(parse_error(head + R"({"op": "reroute_curve", "curve": 1, "through": [0, 0, 0], "thru": 1}]})")
                .find("unknown key \"thru\" (reroute_curve takes curve, through)"),
            std::string::npos);
  EXPECT_NE(parse_error(head + R"({"op": "replace_segment", "curve": 1, "from": [0, 0, 0], "to": [1, 0, 0], "via": [0, 0, 0]}]})")
                .find("\"via\"[0] must be a position"),
            std::string::npos);
  EXPECT_NE(parse_error(head + R"({"op": "merge", "patches": [1]}]})").find("\"patches\" must be two patch ids"), std::string::npos);
  EXPECT_NE(parse_error(head + R"({"op": "quadrangulate", "how": 1}]})").find("quadrangulate takes walk"), std::string::npos);
}

TEST(EditScript, files) {
  test::TempDir dir;
  EXPECT_THROW(read_edit_script(dir / "missing.json"), IoError);
  EXPECT_THROW(read_edit_script(dir.path()), IoError);
  test::write_file(dir / "e.json", R"({"format": "meshfit-edits/1", "edits": [{"op": "add_corner", "at": [1, 2, 3]}]})");
  const EditScript s = read_edit_script(dir / "e.json");
  EXPECT_EQ(s.source, (dir / "e.json").string());
  EXPECT_EQ(std::get<AddCornerEdit>(s.edits.at(0)).at, Vec3(1, 2, 3));
}

}  // namespace
}  // namespace meshfit
