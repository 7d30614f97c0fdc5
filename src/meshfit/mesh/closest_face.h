#pragma once
//! \file
//! The closest point of a mesh to a point in space: per triangle (Ericson's Voronoi regions) and
//! over a whole mesh through a uniform grid of its faces.

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

//! The closest point to p on triangle (a, b, c).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

//! Where a point is closest to a mesh.
struct ClosestFace {
  Face face;        //!< the face holding the closest point (ties: smallest index)
  Vec3 closest;     //!< the closest point on the mesh
  double distance;  //!< from the point to `closest`
};

//! A uniform grid over the faces' bounding boxes (CSR form, cells about an edge long, about two per
//! face at most), for many closest-point queries on one mesh. Keeps a reference to the mesh.
class FaceGrid {
 public:
  //! \pre the mesh has a vertex
  explicit FaceGrid(const SurfaceMesh& mesh);
  //! The closest face to p; stops early (returning no face, with a distance past `limit`) once
  //! nothing within `limit` can remain.
  ClosestFace closest(const Vec3& p, double limit = std::numeric_limits<double>::infinity()) const;
  //! Every face tried, for the messages about a point far from the mesh.
  ClosestFace brute_force(const Vec3& p) const;

 private:
  void test(const Vec3& p, std::int32_t f, ClosestFace& best) const;
  std::array<long, 3> cell(const Vec3& p) const;
  std::size_t index(long x, long y, long z) const { return static_cast<std::size_t>((x * n_[1] + y) * n_[2] + z); }

  const SurfaceMesh& mesh_;
  Vec3 lo_, hi_;
  double h_ = 1;
  std::array<long, 3> n_{1, 1, 1};
  std::vector<std::uint32_t> offsets_;
  std::vector<std::int32_t> faces_;
};

}  // namespace meshfit
