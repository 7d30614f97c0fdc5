#pragma once
//! \file
//! FitInput: the quad patch network that fit_patches fits, given explicitly on a mesh in which
//! every curve is a chain of mesh edges (a cut mesh, CutLayout). It maps one-to-one onto
//! CutLayout + PatchLayout: per face its patch, per patch its 4 sides (curve, direction) in
//! counter-clockwise order, per curve its vertex chain.
//!
//! Domain convention: patch side k runs from corner k to corner k + 1 and lies on the unit square as
//!   side 0: v = 0, u from 0 to 1     side 1: u = 1, v from 0 to 1
//!   side 2: v = 1, u from 1 to 0     side 3: u = 0, v from 1 to 0
//! so corner 0 is (0,0) and the square is walked counter-clockwise, like the patch seen from
//! outside: S_u x S_v points to the outside of the mesh.

#include <array>
#include <vector>

#include "meshfit/layout/patch_layout.h"
#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

struct FitInput {
  //! Per mesh face, its patch: face_patch.size() == mesh.n_faces(), 0 <= id < patch_sides.size().
  std::vector<PatchId> face_patch;
  //! Per patch, its 4 sides counter-clockwise; side k ends where side k + 1 starts.
  std::vector<std::array<PatchSide, 4>> patch_sides;
  //! Per curve id, its chain of mesh vertices from start corner to end corner (>= 2 vertices,
  //! consecutive ones joined by a mesh edge); empty for an id no patch uses.
  std::vector<std::vector<Vertex>> curve_vertices;

  std::size_t n_patches() const { return patch_sides.size(); }
  std::size_t n_curves() const { return curve_vertices.size(); }
};

//! The vertices of side `k` of patch `p` in the patch's traversal order (the curve's chain, reversed
//! when the side runs backward).
std::vector<Vertex> side_vertices(const FitInput& input, std::size_t p, int k);

//! Checks the invariants above: sizes and ids in range, each chain >= 2 vertices joined by edges,
//! consecutive sides meeting at a common corner vertex, every curve on at most two patch sides,
//! every patch owning at least one face, each patch's boundary loop passing every vertex once (so a
//! curve on two sides of one patch, a seam, is refused).
//! \throw InvalidInputError naming the first violation (patch, side, curve).
void validate_fit_input(const SurfaceMesh& mesh, const FitInput& input);

//! Builds a FitInput from each patch's 4 side chains (counter-clockwise, side k from corner k to
//! corner k + 1): sides with the same vertices, in either direction, become one curve.
//! \throw InvalidInputError when a chain is shorter than 2 vertices or more than two sides share a curve.
FitInput fit_input_from_side_chains(std::vector<PatchId> face_patch,
                                    const std::vector<std::array<std::vector<Vertex>, 4>>& side_chains);

//! The FitInput of a cut layout: live patches numbered densely in id order (`patch_origin[p]` is
//! the layout's id of fit patch p), curve ids kept.
//! \throw InvalidInputError when a live patch is not a quad.
FitInput fit_input_from_layout(const PatchLayout& layout, const CutLayout& cut, std::vector<PatchId>* patch_origin = nullptr);

}  // namespace meshfit
