#include "meshfit/layout/edit_transaction.h"

namespace meshfit {
namespace detail {

void check_edited_layout(PatchLayout& edited, std::string_view operation, std::optional<CutLayout>* cut) {
  edited.update_wings();
  if (cut) {
    // cut() fails on the layouts that the validator reports (it stops at the first problem):
    // those are validated without it, so the messages are the same either way.
    try {
      cut->emplace(edited.cut());
    } catch (const TopologyError&) {
      cut->reset();
    }
  }
  const std::vector<LayoutViolation> violations = validate_layout(edited, cut && *cut ? &**cut : nullptr);
  if (violations.empty()) return;
  std::string message = std::string(operation) + " refused, it would break the layout:";
  for (const LayoutViolation& v : violations) message += "\n  " + v.message;
  throw EditRefused(message);
}

template <class Element, class IdType>
const Element& live_element(const std::vector<Element>& elements, IdType id, const char* kind, std::string_view operation) {
  if (!id.valid() || id.index() >= elements.size())
    throw InvalidInputError(std::string(operation) + ": there is no " + kind + " " + (id.valid() ? std::to_string(id.value()) : "(none)") +
                            " (the layout has " + std::to_string(elements.size()) + ")");
  const Element& e = elements[id.index()];
  if (!e.alive) throw InvalidInputError(std::string(operation) + ": " + kind + " " + std::to_string(id.value()) + " was removed by an earlier edit");
  return e;
}

}  // namespace detail

const Patch& live_patch(const PatchLayout& layout, PatchId p, std::string_view operation) {
  return detail::live_element(layout.patches(), p, "patch", operation);
}
const Curve& live_curve(const PatchLayout& layout, CurveId k, std::string_view operation) {
  return detail::live_element(layout.curves(), k, "curve", operation);
}
const LayoutCorner& live_corner(const PatchLayout& layout, CornerId c, std::string_view operation) {
  return detail::live_element(layout.corners(), c, "corner", operation);
}

}  // namespace meshfit
