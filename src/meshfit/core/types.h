#pragma once
//! \file
//! Small value types shared by all modules: 3D vectors and strongly typed ids.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace meshfit {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

//! A 0-based index that cannot be mixed up with an index of another kind.
//! The default-constructed id is invalid.
template <class Tag>
class Id {
 public:
  using value_type = std::int32_t;
  constexpr Id() = default;
  constexpr explicit Id(value_type v) : v_(v) {}
  constexpr explicit Id(std::size_t v) : v_(static_cast<value_type>(v)) {}
  constexpr value_type value() const { return v_; }
  constexpr std::size_t index() const { return static_cast<std::size_t>(v_); }
  constexpr bool valid() const { return v_ >= 0; }
  constexpr auto operator<=>(const Id&) const = default;

 private:
  value_type v_ = -1;
};

struct VertexTag {};
struct HalfedgeTag {};
struct EdgeTag {};
struct FaceTag {};
using Vertex = Id<VertexTag>;
using Halfedge = Id<HalfedgeTag>;
using Edge = Id<EdgeTag>;
using Face = Id<FaceTag>;

}  // namespace meshfit

template <class Tag>
struct std::hash<meshfit::Id<Tag>> {
  std::size_t operator()(meshfit::Id<Tag> id) const noexcept { return std::hash<std::int32_t>{}(id.value()); }
};
