#pragma once
//! \file
//! Initial parameters of a quad patch's mesh vertices on the unit square (paper §3.1), by two
//! methods: the paper's projection onto a surface built from the four boundaries (a bilinearly
//! blended Coons patch of the arc-length-parametrized sides), or a mean-value map.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include "meshfit/core/types.h"
#include "meshfit/fit/fit_input.h"

namespace meshfit {

enum class Parametrization {
  //! Closest point on the Coons patch of the four boundary polylines (arc length on each side),
  //! found by a grid search and a clamped Gauss-Newton iteration. Can fold where the patch bulges
  //! far from that surface.
  coons,
  //! Mean-value (Floater) weights, boundary fixed on the square by arc length: a convex
  //! combination map with positive weights, hence one-to-one (Tutte/Floater).
  harmonic,
  //! Per patch: coons unless that folds a face, then harmonic.
  automatic,
};

//! "coons" / "harmonic" / "auto".
const char* parametrization_name(Parametrization method);
//! The method named "coons", "harmonic" or "auto"; nullopt for any other text.
std::optional<Parametrization> parse_parametrization(std::string_view name);

//! A patch as a disk of faces with its boundary loop.
struct PatchDisk {
  std::vector<Face> faces;        //!< the patch's faces (face_patch == p), ascending
  //! Boundary loop first, counter-clockwise from corner 0, each vertex once (sides' chains joined,
  //! shared corners not repeated); then the interior vertices, ascending.
  std::vector<Vertex> vertices;
  std::size_t n_boundary = 0;
  std::array<std::size_t, 4> corners{};  //!< index into `vertices` of corner k (start of side k)
};

//! The disk of patch p of the input.
//! \throw TopologyError when a face vertex off the boundary loop has a neighbouring face in another
//!        patch (the sides do not enclose the patch's faces).
PatchDisk patch_disk(const SurfaceMesh& mesh, const FitInput& input, std::size_t p);
//! The same with the patch's faces given (all faces f with face_patch[f] == p, ascending).
PatchDisk patch_disk(const SurfaceMesh& mesh, const FitInput& input, std::size_t p, std::vector<Face> faces);

//! t[i] = arc length from chain[0] to chain[i] over the chain's length: t.front() == 0 and
//! t.back() == 1 exactly, non-decreasing. A zero-length chain gets uniform parameters.
std::vector<double> arc_length_parameters(const SurfaceMesh& mesh, const std::vector<Vertex>& chain);

//! The point of the unit square at parameter s in [0,1] along side k (see fit_input.h).
Vec2 side_to_square(int k, double s);

struct ParametrizeOptions {
  Parametrization method = Parametrization::harmonic;
  //! Coons: start-search grid, samples per direction.
  int coons_grid = 16;
  //! Coons: Gauss-Newton iterations per point.
  int coons_iterations = 30;
};

struct PatchParametrization {
  PatchDisk disk;
  //! uv.size() == disk.vertices.size(); boundary entries exactly on the square's sides, each side by
  //! the arc length of its curve, taken in the curve's own direction (s = t forward, 1 - t backward),
  //! so both patches of a curve put its vertices at the same curve parameter.
  std::vector<Vec2> uv;
  //! Faces whose (u,v) triangle has non-positive signed area: 0 means the map is one-to-one.
  std::size_t flipped_faces = 0;
  //! The method that made `uv`: coons or harmonic (automatic picks one of them).
  Parametrization method = Parametrization::harmonic;
  //! Faces the Coons map folded when it was computed (coons, automatic), else 0: with automatic, a
  //! positive count is why harmonic was used.
  std::size_t coons_flipped_faces = 0;
};

//! Parametrizes patch p of the input onto the unit square.
//! \throw TopologyError as patch_disk; SolverError when the mean-value system cannot be solved.
PatchParametrization parametrize_patch(const SurfaceMesh& mesh, const FitInput& input, std::size_t p,
                                       const ParametrizeOptions& options = {});

//! The same for a disk already extracted (patch_disk); `p` is its patch.
PatchParametrization parametrize_patch(const SurfaceMesh& mesh, const FitInput& input, std::size_t p, PatchDisk disk,
                                       const ParametrizeOptions& options = {});

//! Number of folded faces of the disk: (u,v) triangle of non-positive signed area, except that a
//! face with all three vertices on the boundary (three consecutive vertices of one side lie on one
//! edge of the square, a segment by construction) counts only when its area is negative.
//! \pre uv.size() == disk.vertices.size()
std::size_t count_flipped_faces(const SurfaceMesh& mesh, const PatchDisk& disk, const std::vector<Vec2>& uv);

}  // namespace meshfit
