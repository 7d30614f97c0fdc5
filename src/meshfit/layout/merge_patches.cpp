#include "meshfit/layout/merge_patches.h"

#include <string>

namespace meshfit {
namespace detail {

std::vector<CurveId> shared_curves(const PatchLayout& layout, PatchId a, PatchId b) {
  std::vector<CurveId> shared;
  for (const PatchSide& s : layout.patch(a).sides)
    for (const PatchSide& t : layout.patch(b).sides)
      if (s.curve == t.curve) shared.push_back(s.curve);
  return shared;
}

void merge_triangles_unchecked(PatchLayout& layout, PatchId a, PatchId b) {
  constexpr const char* op = "merge";
  live_patch(layout, a, op);
  live_patch(layout, b, op);
  const std::string names = "patches " + std::to_string(a.value()) + " and " + std::to_string(b.value());
  if (a == b) throw EditRefused(std::string(op) + ": cannot merge patch " + std::to_string(a.value()) + " with itself");
  for (PatchId p : {a, b})
    if (!layout.patch(p).is_triangle())
      throw EditRefused(std::string(op) + ": patch " + std::to_string(p.value()) + " has " + std::to_string(layout.patch(p).sides.size()) +
                        " sides; only two triangles merge into a quad");
  const std::vector<CurveId> shared = shared_curves(layout, a, b);
  if (shared.size() != 1)
    throw EditRefused(std::string(op) + ": " + names + " share " + std::to_string(shared.size()) +
                      " curves (they must share exactly one)");
  const CurveId k = shared[0];
  // a = [k, x, y], b = [k, u, w] (rotated): the quad is x, y, u, w.
  auto after = [&](PatchId p) {
    std::vector<PatchSide> out;
    const auto& sides = layout.patch(p).sides;
    const std::size_t i = layout.patch(p).side_along(k);
    for (std::size_t j = 1; j < sides.size(); ++j) out.push_back(sides[(i + j) % sides.size()]);
    return out;
  };
  std::vector<PatchSide> quad = after(a);
  for (const PatchSide& s : after(b)) quad.push_back(s);
  layout.remove_patch(b);
  layout.set_sides(a, std::move(quad));
  layout.remove_curve(k);
}

}  // namespace detail

void merge_triangles(PatchLayout& layout, PatchId a, PatchId b) {
  apply_edit(layout, "merge", [&](PatchLayout& l) { detail::merge_triangles_unchecked(l, a, b); });
}

}  // namespace meshfit
