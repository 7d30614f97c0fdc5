#pragma once
//! \file
//! Automatic all-quad layouts (paper §2.4, for fully automatic runs): adjacent triangle patches are
//! paired by a maximum matching and merged into quads. Two triangles left over with quads between
//! them are joined by walking one to the other (the paper's split and merge, repeated): each quad
//! on the way is split by a diagonal into two triangles, the one beside the walking triangle is
//! merged with it, the other walks on, and the last merges with the second triangle; a strip of k
//! quads becomes k + 1 quads. A triangle still alone walks the same way to the nearest patch side
//! on the mesh boundary, which gets a corner at its middle (nothing lies across it). Each triangle
//! still left over (a closed component with an odd count cannot have one) is split into three quads (a corner at
//! the middle of each side, a centre corner, three curves), and every split side is carried
//! straight through the quads beyond it (a quad crossed once becomes two quads, crossed in both
//! directions four) until the strip reaches the mesh boundary, a side split already, or another
//! left-over triangle. The result has quads only, on any valid layout (open or closed, any genus,
//! several components).

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "meshfit/layout/edit_transaction.h"
#include "meshfit/layout/patch_layout.h"

namespace meshfit {

struct QuadrangulateOptions {
  //! Pair adjacent triangles first (off: every triangle is split into three quads).
  bool merge = true;
  //! When set, the pairs of triangles across a curve it accepts are matched first (before the
  //! shape score orders the rest) and kept (the augmenting paths that enlarge the matching do not
  //! re-pair them): e.g. to repeat an earlier quadrangulation's pairing
  //! (QuadrangulateReport::merged_across) after a local edit, so that patches far from the edit
  //! stay as they were. It is asked about every curve between two triangles, once.
  std::function<bool(const PatchLayout&, CurveId)> prefer_merge_across{};
  //! Join left-over triangles through the quads between them, and walk those still alone to the
  //! mesh boundary (see the file comment): pairs first, nearest first (fewest quads between), each
  //! quad on one walk at most. When the result would be invalid the layout is quadrangulated again
  //! without walking. Off: every left-over triangle is split.
  bool walk_triangles = true;
  //! Split every curve at its middle, not only those of left-over triangles and their strips:
  //! every quad becomes four quads and every triangle three (see subdivide_layout).
  bool split_all = false;
  //! Pair so that every corner off the mesh boundary stays inside three patches or more (no
  //! doublet, see doublet_corners): a merge across a curve takes a patch from both its ends, so a
  //! corner takes at most its triangle count minus three; walks choose routes and diagonals that
  //! keep it, and take a route that does not only where there is none. This pairing leaves more
  //! triangles unpaired; quadrangulate keeps its result unless it splits more triangles than the
  //! pairing without it and costs more than patches_per_doublet extra patches per doublet avoided,
  //! has a quad corner under 2 degrees where that one has none, or is refused. (A closed surface
  //! with four tiles, four triangles, pairs into a pillow of two quads with four doublets, or splits
  //! into twelve quads with none.) Off: pair as many triangles as possible.
  bool keep_corners_in_three = true;
  static constexpr std::size_t patches_per_doublet = 4;
  //! Mesh edges sharper than this (degrees) are creases: with keep_corners_in_three, a doublet a
  //! walk leaves is merged into one quad unless its corner is on a crease line.
  double crease_angle = 45;
  //! Smooth the curves that cross a quad by plane intersection (§2.3) when the plane curve stays
  //! inside the quad and is at most max_length_ratio times the straight route.
  bool smooth = true;
  double max_length_ratio = 1.2;
  //! Patches with more faces (in the cut mesh) are routed by shortest-path search first, and embedded
  //! (Tutte: straight segments that cannot fail, but a sparse solve over the patch) only when the
  //! search finds no room; smaller ones are embedded straight away.
  std::size_t max_embedded_faces = 20000;
};

//! Shape statistics of a layout's quads. A corner angle is the angle between the two sides' first
//! fifths (their chords from the corner to the point at 20% of their arc length), in [0, 180]
//! (unsigned: a reflex corner reads as its complement to 360, since the surface normal at a corner
//! on a crease is too ambiguous to orient it); a quad's side
//! ratio is its longest side's arc length over its shortest's. All zero when there are no quads.
struct QuadQuality {
  std::size_t quads = 0;
  double angle_min = 0, angle_max = 0, angle_median = 0;  //!< degrees
  double ratio_max = 0, ratio_median = 0;
};

struct QuadrangulateReport {
  std::size_t triangles_before = 0, quads_before = 0;
  std::size_t pairs_merged = 0;       //!< triangle pairs merged into a quad
  //! Per merged pair, the curve between the two triangles (an id of the input layout; it is gone
  //! from the result).
  std::vector<CurveId> merged_across;
  std::size_t triangles_walked = 0;   //!< left-over triangles joined in pairs through quads (twice the walks)
  std::size_t triangles_to_boundary = 0;  //!< left-over triangles walked to the mesh boundary
  std::size_t quads_walked = 0;       //!< quads split on the way (each becomes half of two quads)
  std::size_t triangles_split = 0;    //!< left-over triangles split into three quads
  std::size_t quads_split_two = 0;    //!< quads crossed by one strip (into two)
  std::size_t quads_split_four = 0;   //!< quads crossed by two strips (into four)
  std::size_t quads_after = 0;
  std::size_t smoothed = 0;           //!< strip curves replaced by their plane curve
  std::size_t embedded_patches = 0;   //!< split patches routed in their Tutte embedding (the others by search)
  //! Corners of the result off the mesh boundary inside exactly two patches (doublet_corners).
  std::size_t doublet_corners = 0;
  //! Whether the result is that of the pairing with QuadrangulateOptions::keep_corners_in_three.
  bool corners_kept_in_three = false;
  std::size_t doublets_merged = 0;  //!< doublets left by its walks, their two quads merged into one
  QuadQuality before, after;          //!< of the input's quads, of the result's
};

//! Makes every patch of `layout` a quad (see the file comment). Untouched quads keep their ids; a
//! merged pair keeps the smaller id; a split patch keeps its id for one of its pieces.
//! \throw EditRefused when the layout cannot be quadrangulated: a patch with no mesh vertex inside
//!        for a centre corner, a side that crosses a single mesh face (no point to split it at), or
//!        an invalid result (a bug); `layout` is unchanged. The message names the patch or curve.
//! With `cut`, `*cut` receives the result's `layout.cut()`, made once while validating the result
//! (see apply_edit), so the caller need not cut again; it is left as it was when refused.
QuadrangulateReport quadrangulate(PatchLayout& layout, const QuadrangulateOptions& options = {},
                                  std::optional<CutLayout>* cut = nullptr);

//! One level of subdivision of the patch layout, for finer fits: every curve is split at its
//! arc-length middle, every quad becomes four quads around a new centre corner and every triangle
//! three (quadrangulate with `merge = false, split_all = true`). Patch count x4 for quads. When a
//! curve crosses a single mesh face (no point inside for its middle), the layout first moves to a
//! finer mesh around such curves (refine_layout_mesh), and when a patch is too coarse for its centre
//! corner, along every curve (up to two passes): `layout.base_ptr()` is then a new mesh with
//! the old one's vertices first and the same point set.
//! \throw EditRefused as quadrangulate (a patch too coarse for a centre corner); `layout` is unchanged.
QuadrangulateReport subdivide_layout(PatchLayout& layout, QuadrangulateOptions options = {}, std::optional<CutLayout>* cut = nullptr);

//! The corners off the mesh boundary inside exactly two patches (doublets). The two patches cover
//! the whole turn around such a corner, so each is nearly flat there (a corner angle near 180
//! degrees) and the fitted surfaces fold or lose their normal next to it; pairing triangles makes
//! them where it merges across curves at a corner of three triangles (see keep_corners_in_three).
std::size_t doublet_corners(const PatchLayout& layout);

//! The quad-shape statistics of a layout.
QuadQuality quad_quality(const PatchLayout& layout);

}  // namespace meshfit
