#include "meshfit/layout/edit_user_corners.h"

#include <limits>

#include "meshfit/layout/detail/curve_cut.h"
#include "meshfit/layout/detail/edit_routing.h"

namespace meshfit {
namespace {

void segment_again(PatchLayout& layout, std::vector<Vec3> user_corners, const SegmentLayoutOptions& options, const char* op,
                   SegmentedLayout* segmentation) {
  SegmentLayoutOptions o = options;
  o.tiles.corners.clear();
  for (std::size_t i = 0; i < user_corners.size(); ++i) o.tiles.corners.push_back({user_corners[i], std::string(op) + ": user corner " + std::to_string(i)});
  SegmentedLayout segmented;
  apply_edit(layout, op, [&](PatchLayout& l) {
    segmented = segment_layout(l.base_ptr(), o);
    l = std::move(segmented.rough.layout);
    l.user_corners = std::move(user_corners);
  });
  if (segmentation) *segmentation = std::move(segmented);
}

}  // namespace

void add_user_corner(PatchLayout& layout, const Vec3& at, const SegmentLayoutOptions& options, SegmentedLayout* segmentation) {
  constexpr const char* op = "add_corner";
  std::vector<Vec3> corners = layout.user_corners;
  corners.push_back(detail::snap_to_mesh(layout.base(), at, std::string(op) + ": the new corner").closest);
  segment_again(layout, std::move(corners), options, op, segmentation);
}

void remove_user_corner(PatchLayout& layout, const Vec3& at, const SegmentLayoutOptions& options, SegmentedLayout* segmentation) {
  constexpr const char* op = "remove_corner";
  const SurfaceMesh& mesh = layout.base();
  std::vector<Vec3> corners = layout.user_corners;
  if (corners.empty()) throw InvalidInputError(std::string(op) + ": the layout has no user corners");
  std::size_t nearest = 0;
  for (std::size_t i = 1; i < corners.size(); ++i)
    if ((corners[i] - at).norm() < (corners[nearest] - at).norm()) nearest = i;
  const double tolerance = 0.01 * mesh.bounding_box().diagonal(), distance = (corners[nearest] - at).norm();
  if (distance > tolerance)
    throw InvalidInputError(std::string(op) + ": no user corner near " + detail::format_position(at) + ": the nearest, user corner " +
                            std::to_string(nearest) + " at " + detail::format_position(corners[nearest]) + ", is " +
                            std::to_string(distance) + " away (at most " + std::to_string(tolerance) + ", 1% of the mesh's size)");
  corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(nearest));
  segment_again(layout, std::move(corners), options, op, segmentation);
}

void resegment(PatchLayout& layout, const SegmentLayoutOptions& options) { segment_again(layout, layout.user_corners, options, "resegment", nullptr); }

}  // namespace meshfit
