// The corner reader (text lines or JSON) on arbitrary bytes, then snapping what it read to the fixed
// mesh, as `meshfit segment --corners` does.

#include "fuzz_support.h"
#include "meshfit/segmentation/corners.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  meshfit::fuzz::refuse_only_with_errors([&] {
    const auto points = meshfit::parse_corner_points(meshfit::fuzz::as_text(data, size), "fuzz");
    for (const meshfit::CornerPoint& p : points)
      if (!p.position.allFinite()) std::abort();  // the reader's contract: finite points only
    (void)meshfit::snap_corners(*meshfit::fuzz::fixed_mesh(), points);
  });
  return 0;
}
