#pragma once
//! \file
//! Moving a layout onto a finer mesh where it is too coarse for an edit: a curve that crosses a
//! single mesh face has no point inside to put a new corner on. The layout's cut mesh (where every
//! curve is a chain of edges) is refined 1-to-4 around such curves (refine_faces: midpoint splits,
//! same surface) and the layout is carried over unchanged: same corners, curves and patches, ids kept.

#include <span>
#include <vector>

#include "meshfit/layout/patch_layout.h"

namespace meshfit {

//! The live curves whose path, as cut_mesh snaps it, is a single segment across a face (its two
//! points are on no common edge), in id order.
std::vector<CurveId> curves_crossing_single_face(const PatchLayout& layout);

//! The same layout on a finer base mesh: `layout.cut()`'s mesh with the faces around the vertices of
//! `curves` (and `rings` more vertex rings) split 1-to-4. Every curve becomes a path of vertices of
//! the new mesh, every corner a vertex; the new mesh keeps the old base's vertices first with their
//! indices, and covers the same point set.
//! \throw TopologyError when the layout cannot be cut (as PatchLayout::cut).
PatchLayout refine_layout_mesh(const PatchLayout& layout, std::span<const CurveId> curves, int rings = 1);

}  // namespace meshfit
