#include "fuzz_support.h"

#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit::fuzz {

std::shared_ptr<const SurfaceMesh> fixed_mesh() {
  static const auto mesh = std::make_shared<const SurfaceMesh>(build_mesh_or_throw(shapes::icosphere(3)).mesh);
  return mesh;
}

const PatchLayout& fixed_layout() {
  static const PatchLayout layout = segment_layout(fixed_mesh()).rough.layout;
  return layout;
}

}  // namespace meshfit::fuzz
