#pragma once
//! \file
//! BrepShape: an OpenCASCADE boundary representation (faces, shells, solids) held behind an
//! opaque handle, so that users of this header need no OpenCASCADE headers; and its summary.

#include <cstddef>
#include <memory>
#include <string>

namespace meshfit {

//! What a B-rep holds, counted over the whole shape.
struct ShapeSummary {
  std::size_t faces = 0;
  std::size_t shells = 0;
  std::size_t closed_shells = 0;  //!< shells in which every edge is shared by two faces
  std::size_t solids = 0;
  //! Sum of the solids' volumes: positive unless a solid is inside out. A solid whose faces are all
  //! whole polynomial B-spline surfaces (as build_brep makes them) by exact Gauss quadrature of
  //! the divergence theorem over each face's knot spans, others by BRepGProp; both agree to
  //! round-off (general_solid_volume).
  double volume = 0;
  //! Edges on one face only (seam and degenerate edges excluded).
  std::size_t free_edges = 0;
  //! The free edges joined into wires (ShapeAnalysis_FreeBounds): closed loops plus open chains.
  std::size_t free_edge_loops = 0;
  std::size_t open_free_edge_chains = 0;  //!< the part of free_edge_loops that is not closed
  bool valid = false;          //!< BRepCheck_Analyzer found no problem
  std::string check_message;   //!< the analyzer's first problems (sub-shape and status); empty when valid
};

//! An OpenCASCADE shape (TopoDS_Shape). Move-only; the empty handle holds a null shape.
class BrepShape {
 public:
  struct Impl;  //!< defined in detail/occt_shape.h
  BrepShape();
  explicit BrepShape(std::unique_ptr<Impl> impl);
  ~BrepShape();
  BrepShape(BrepShape&&) noexcept;
  BrepShape& operator=(BrepShape&&) noexcept;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

//! Sum of the solids' volumes by BRepGProp alone, the general integration summarize_shape falls
//! back to: its fixed Gauss rule (relative_error 0; on fitted bicubic faces a few 1e-6 off the
//! exact value) or its adaptive one to the given relative error (much slower).
double general_solid_volume(const BrepShape& shape, double relative_error = 0);

//! Counts the shape's faces, shells, solids and free edges and checks it with BRepCheck_Analyzer.
ShapeSummary summarize_shape(const BrepShape& shape);

}  // namespace meshfit
