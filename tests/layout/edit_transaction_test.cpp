#include "meshfit/layout/edit_transaction.h"

#include <gtest/gtest.h>

#include <optional>

#include "layout_test_util.h"

namespace meshfit {
namespace {

TEST(EditTransaction, a_valid_edit_is_committed) {
  PatchLayout layout = test::four_quads();
  // Reversing an interior curve and every side using it is a valid (if pointless) edit.
  std::size_t inner = 0;
  while (layout.curves()[inner].on_mesh_boundary()) ++inner;
  const CurveId id(inner);
  apply_edit(layout, "reverse", [id](PatchLayout& l) {
    test::tamper(l, [id](LayoutTables& t) {
      Curve& k = t.curves[id.index()];
      std::swap(k.start, k.end);
      std::reverse(k.path.begin(), k.path.end());
      std::swap(k.left, k.right);
      for (Patch& p : t.patches)
        for (PatchSide& s : p.sides)
          if (s.curve == id) s.forward = !s.forward;
    });
  });
  EXPECT_EQ(layout.curves()[inner].start, test::four_quads().curves()[inner].end);
  EXPECT_TRUE(validate_layout(layout).empty());
}

TEST(EditTransaction, an_invalid_result_is_refused_and_the_layout_is_unchanged) {
  PatchLayout layout = test::four_quads();
  const PatchLayout before = layout;
  try {
    apply_edit(layout, "drop side", [](PatchLayout& l) { test::tamper(l, [](LayoutTables& t) { t.patches[0].sides.pop_back(); }); });
    FAIL() << "no refusal";
  } catch (const EditRefused& e) {
    EXPECT_NE(std::string(e.what()).find("drop side refused"), std::string::npos) << e.what();
  }
  test::expect_same_layout(layout, before);
}

TEST(EditTransaction, topology_errors_of_the_edit_become_refusals) {
  PatchLayout layout = test::four_quads();
  const PatchLayout before = layout;
  EXPECT_THROW(apply_edit(layout, "fail", [](PatchLayout& l) {
    l.set_path(CurveId(1), {});
    throw TopologyError("no room");
  }), EditRefused);
  test::expect_same_layout(layout, before);
}

TEST(EditTransaction, hands_back_the_cut_it_validated_and_keeps_the_old_one_when_refused) {
  PatchLayout layout = test::four_quads();
  std::optional<CutLayout> cut;
  // Dropping a side leaves a patch whose sides do not meet: refused, the cut untouched.
  EXPECT_THROW(apply_edit(layout, "drop side", [](PatchLayout& l) { test::tamper(l, [](LayoutTables& t) { t.patches[0].sides.pop_back(); }); }, &cut), EditRefused);
  EXPECT_FALSE(cut.has_value());
  apply_edit(layout, "nothing", [](PatchLayout&) {}, &cut);
  ASSERT_TRUE(cut.has_value());
  test::expect_same_cut(*cut, layout.cut());
  const CutLayout kept = *cut;
  EXPECT_THROW(apply_edit(layout, "drop side", [](PatchLayout& l) { test::tamper(l, [](LayoutTables& t) { t.patches[0].sides.pop_back(); }); }, &cut), EditRefused);
  ASSERT_TRUE(cut.has_value());
  test::expect_same_cut(*cut, kept);
}

TEST(EditTransaction, unknown_and_removed_ids_are_invalid_input) {
  PatchLayout layout = test::four_quads();
  EXPECT_THROW(live_patch(layout, PatchId(99), "merge"), InvalidInputError);
  EXPECT_THROW(live_curve(layout, CurveId(), "reroute"), InvalidInputError);
  test::tamper(layout, [](LayoutTables& t) { t.corners[2].alive = false; });
  try {
    live_corner(layout, CornerId(2), "move_corner");
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("move_corner: corner 2 was removed"), std::string::npos) << e.what();
  }
  EXPECT_EQ(&live_patch(layout, PatchId(1), "x"), &layout.patches()[1]);
}

}  // namespace
}  // namespace meshfit
