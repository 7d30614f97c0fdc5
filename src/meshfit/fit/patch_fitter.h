#pragma once
//! \file
//! Global least squares over a quad patch network with shared boundary unknowns (paper §3.2,
//! Step 1): every patch n_u by n_v control points on clamped uniform knots (the counts per strip,
//! control_point_map.h); corners shared by all patches around them, curve-interior control points
//! by the curve's two patches, the rest owned by one patch. One sparse SPD normal matrix, one factorization, three right-hand sides.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "meshfit/core/error.h"
#include "meshfit/core/types.h"
#include "meshfit/fit/continuity.h"
#include "meshfit/fit/control_point_map.h"
#include "meshfit/fit/fit_input.h"
#include "meshfit/fit/linear_solver.h"
#include "meshfit/fit/thin_plate.h"
#include "meshfit/spline/uniform_basis.h"

namespace meshfit {

//! The points being fitted and their parameters.
//! Patch points lie inside a patch and have (u,v) on its square; curve points lie on a curve (its
//! chain's interior vertices, and each corner once, on the first curve that ends there) and have a
//! parameter t along the curve in the curve's own direction. A curve point depends only on the
//! curve's n control points, which both patches share, so it has one parameter for both patches.
struct FitPoints {
  std::vector<std::size_t> patch_begin;  //!< patch p owns [patch_begin[p], patch_begin[p + 1]); size #patches + 1
  std::vector<Vec3> patch_positions;
  std::vector<Vec2> patch_uv;             //!< in [0,1]^2
  std::vector<std::size_t> curve_begin;  //!< curve c owns [curve_begin[c], curve_begin[c + 1]); size #curves + 1
  std::vector<Vec3> curve_positions;
  std::vector<double> curve_t;            //!< in [0,1], curve direction
  std::vector<std::uint8_t> curve_fixed;  //!< 1 for corners: t stays 0 or 1
  //! 1 for a point at a data vertex (make_fit_points), 0 for the extra points between them.
  std::vector<std::uint8_t> patch_data, curve_data;
  std::size_t size() const { return patch_positions.size() + curve_positions.size(); }
};

//! Unknowns held at given values instead of fitted: unknowns[k] (distinct ids of corner or curve
//! unknowns, i.e. < n_corners + #curves * (n - 2)) is values[k].
struct FixedUnknowns {
  std::vector<std::int32_t> unknowns;
  std::vector<Vec3> values;
  bool empty() const { return unknowns.empty(); }
};

//! Minimizes  sum_points |S(params) - point|^2 + sum_patches lambda_p E_tp(S_p)  over the shared
//! unknowns, E_tp = integral over [0,1]^2 of |S_uu|^2 + 2 |S_uv|^2 + |S_vv|^2 (exact, Gauss-Legendre
//! with degree + 1 nodes per knot span) and lambda_p = smoothing * N_p * h_u^2 h_v^2, N_p the points
//! of patch p (including those on its sides) per unit domain area and h_u = 1 / (n_u - degree),
//! h_v = 1 / (n_v - degree) the knot spacings. Normalization: both terms scale with length^2 (the domain is the unit square whatever
//! the patch's size), so the result scales with the mesh; N_p makes the weight independent of the
//! sampling density and h^4 of the resolution (the thin-plate band of one control point grows like
//! (n - degree)^2 while the data's shrinks like N_p / (n - degree)^2): the fairness term is about
//! `smoothing` times the data term on the diagonal. The thin plate pulls curvature to zero at patch
//! sides (its natural boundary condition), a bias of about smoothing * h^2 * |S_uu| there.
//!
//! The normal matrix depends on the parameters: each `solve` re-assembles and refactorizes it
//! numerically (SparseCholesky, linear_solver.h), reusing the ordering and symbolic analysis of
//! the first call.
//! Each patch's interior unknowns couple only to that patch: where every patch has at most 484 of
//! them (n <= 24 with one boundary row, n <= 26 with two) they are eliminated per patch (static condensation, dense Cholesky, in parallel) and
//! only the corners' and curves' unknowns form the sparse system.
//! Fixed unknowns (FixedUnknowns) are eliminated from the sparse system: A_free,fixed x_fixed moves
//! to the right-hand side and their rows and columns become those of the identity (the pattern,
//! and so the symbolic factorization, stays); the solution then holds exactly the given values, and
//! the condensed interiors are recovered from them. Fixing every boundary unknown of a patch still
//! fits its interior.
//! Assembly runs per patch and per curve in parallel (TBB), a patch with many points over fixed
//! chunks of them, into private buffers summed in a fixed order, so results do not depend on the
//! thread count. Only the upper half of each symmetric local band is accumulated.
class PatchFitter {
 public:
  //! \pre `map` and the point counts in `points` stay as given for the fitter's life (only the
  //!      parameters may change between solves).
  //! \throw InvalidInputError when a fixed unknown is out of range, repeated, not a corner or curve
  //!        unknown, or its value is not finite.
  //! `penalties`: quadratic forms x^T M x added to the objective (the same for x, y and z and for
  //! every solve, e.g. continuity.h's G1 conditions); with condensation their unknowns must all be
  //! boundary unknowns (ControlPointMap::boundary_rows 2 for terms on the rows next to the sides).
  //! `min_weight_points`: N_p of the fairness weight is at least this times the patch's control
  //! points (for points too few to determine a patch, where the thin plate has to).
  PatchFitter(ControlPointMap map, const FitPoints& points, double smoothing, FixedUnknowns fixed = {},
              std::vector<QuadraticTerm> penalties = {}, double min_weight_points = 0);

  //! Control points of all unknowns at the points' current parameters: result.size() == n_unknowns;
  //! fixed unknowns are bitwise their given values.
  //! \throw SolverError when the normal matrix is not positive definite (too few points for the
  //!        control points and no smoothing) or the solution is not finite.
  std::vector<Vec3> solve(const FitPoints& points);
  //! The flag `solve` polls (core/cancel.h) in its assembly and factorization: once it is set,
  //! `solve` throws Cancelled. Null (the default): never.
  void set_cancel(const std::atomic<bool>* flag) {
    cancel_ = flag;
    cholesky_.set_cancel(flag);
  }

  const ControlPointMap& map() const { return map_; }
  //! The fairness weights lambda_p.
  const std::vector<double>& fairness_weights() const { return lambda_; }
  //! Multiplies patch `patch`'s fairness weight by `factor` (> 0) for the solves from now on; the
  //! pattern and the symbolic factorization stay.
  void scale_fairness(std::size_t patch, double factor) { lambda_[patch] *= factor; }
  //! Seconds spent in the last solve: assembling, and factorizing + solving.
  double assembly_seconds() const { return assembly_seconds_; }
  double solve_seconds() const { return solve_seconds_; }

 private:
  //! Points per chunk of a patch's assembly: small enough that a large patch (20,000 points) makes
  //! enough chunks for the threads to share evenly.
  static constexpr std::size_t chunk_points = 2048;
  //! Entries per local row: (k, l) with k - i in 0..degree and l - j in -degree..degree (only l >= j
  //! when k == i), at (k - i) * band + (l - j + degree).
  int half_band() const { return (map_.degree + 1) * band_; }

  //! Patches with at most this many interior control points are condensed (see the constructor).
  static constexpr int max_condensed_interior = 484;

  //! What patches of one size n_u by n_v share: the thin-plate band and, with condensation, the
  //! local indices i * n_v + j of the boundary and interior control points (ascending).
  struct Shape {
    int n_u = 0, n_v = 0;
    std::vector<double> fairness;
    std::vector<int> boundary_local, interior_local;
    std::size_t band_size(int half) const { return static_cast<std::size_t>(n_u * n_v * half); }
  };
  const Shape& shape(std::size_t patch) const { return shapes_[shape_of_[patch]]; }
  //! The basis of n control points (made by the constructor for every count of the map).
  const UniformBasis& basis(int n) const { return bases_.at(n); }

  // The constructor's passes, in order.
  //! Sets condensed_, n_boundary_ and the local boundary / interior indices.
  void choose_condensation();
  //! Checks fixed_ and indexes it (fixed_index_). \throw InvalidInputError as the constructor.
  void check_fixed_unknowns();
  //! The lower triangle's pattern of matrix_, the slots of the local systems' entries in it, and the
  //! entries in fixed unknowns' rows or columns.
  void build_pattern();

  // The solve's passes: the local systems, then one of the two solves (each sums them into
  // matrix_ and its right-hand side, eliminates the fixed unknowns and solves).
  //! The patches' and curves' local normal equations (patch_a_, patch_r_, curve_a_, curve_r_).
  void assemble_local_systems(const FitPoints& points);
  //! The sparse solve of all unknowns (patches not condensed). `t0`: when the solve started.
  std::vector<Vec3> solve_full(std::chrono::steady_clock::time_point t0);
  //! The condensed solve: patch interiors eliminated per patch, the boundary unknowns solved sparse.
  std::vector<Vec3> solve_condensed(std::chrono::steady_clock::time_point t0);
  //! Adds the curves' local systems to the matrix values and the right-hand sides.
  void add_curves(double* values, Eigen::MatrixX3d& rhs) const;
  //! Factorizes matrix_ (symbolic analysis once) and solves.
  //! \throw SolverError when not positive definite or the solution is not finite.
  Eigen::MatrixX3d factorize_and_solve(const Eigen::MatrixX3d& rhs);
  SolverError not_positive_definite() const;
  //! Eliminates the fixed unknowns from matrix_ (values assembled) and `rhs` (see the class comment).
  void eliminate_fixed(Eigen::MatrixX3d& rhs);

  ControlPointMap map_;
  int band_;  //!< 2 * degree + 1
  std::vector<Shape> shapes_;
  std::vector<std::uint32_t> shape_of_;  //!< per patch
  std::map<int, UniformBasis> bases_;    //!< per control point count
  //! Condensation: matrix_ then holds only the first n_boundary_ unknowns (corners and curves), and
  //! patch_slots_[q] the slots of the lower triangle of the patch's boundary block.
  bool condensed_ = false;
  std::size_t n_boundary_ = 0;
  std::vector<Eigen::MatrixXd> condensed_l_;   //!< per patch: L, D_II = L L^T (lower triangle)
  std::vector<Eigen::MatrixXd> condensed_x_;   //!< per patch: L^-1 D_IB
  std::vector<Eigen::MatrixX3d> condensed_y_;  //!< per patch: L^-1 r_I (interiors: L^-T (y - X x_B))
  std::vector<double> lambda_;
  //! Per patch: n_u n_v * half_band() slots into matrix_ values (-1: outside the grid).
  std::vector<std::vector<std::int32_t>> patch_slots_;
  //! Per patch: entries whose two control points are one unknown off the diagonal (added twice).
  std::vector<std::vector<std::int32_t>> patch_twice_;
  std::vector<std::vector<std::int32_t>> curve_slots_;  //!< per curve of n points: n * (degree + 1), entry (i, i + d) at i * (degree + 1) + d
  std::vector<std::vector<std::int32_t>> curve_twice_;
  //! Assembly buffers, kept across solves.
  std::vector<std::vector<double>> patch_a_, curve_a_;
  std::vector<std::vector<Vec3>> patch_r_, curve_r_;
  FixedUnknowns fixed_;
  std::vector<QuadraticTerm> penalties_;
  //! The penalties summed per slot of matrix_ (ascending slots): added at every solve.
  std::vector<std::pair<std::int32_t, double>> penalty_entries_;
  std::vector<std::int32_t> fixed_index_;  //!< per row of matrix_: its index in fixed_, -1 when free
  //! Entries of matrix_ in a fixed unknown's row or column: slot, row, column.
  struct FixedEntry {
    std::int32_t slot, row, col;
  };
  std::vector<FixedEntry> fixed_entries_;
  Eigen::SparseMatrix<double> matrix_;  //!< lower triangle of the normal matrix
  SparseCholesky cholesky_;  //!< of matrix_; analyzed at the first solve
  const std::atomic<bool>* cancel_ = nullptr;
  double assembly_seconds_ = 0;
  double solve_seconds_ = 0;
};

}  // namespace meshfit
