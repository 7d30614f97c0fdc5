#pragma once
//! \file
//! Sparse Cholesky factorization A = P^T L L^T P of a symmetric positive definite matrix, by
//! supernodes: columns of L with the same structure below their diagonal block are stored as one
//! dense column-major block and factorized with dense kernels (left-looking: each supernode
//! gathers the updates of the supernodes below it in a fixed order, then a dense Cholesky of its
//! diagonal block and a triangular solve of the rest). The fit's boundary systems (patch networks
//! after static condensation) are made of dense per-patch blocks, so most of the work lands in
//! dense products, several times faster than Eigen's SimplicialLLT (one scalar column at a time).
//! The ordering is Eigen's AMD on the quotient graph of indistinguishable columns (equal patterns,
//! such as a curve's interior unknowns), which keeps each group together and costs a fraction of
//! AMD on all columns (on bunny00's boundary system: 1,024 groups for 4,448 columns, the same fill).
//! The analysis (ordering, elimination tree, supernodes, the update lists and where each matrix
//! entry goes) is done once per pattern; `factorize` is then numeric only. A supernode is factored
//! once every supernode below it in the elimination tree is: large factors run independent subtrees
//! on all cores (TBB), each supernode's arithmetic in a fixed order, so the same values give bitwise
//! the same factor whatever the thread count.

#include <atomic>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace meshfit {

class SupernodalCholesky {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  //! Symbolic analysis of the lower triangle of `a` (entries above the diagonal are ignored).
  //! \pre a is square and compressed, with every diagonal entry stored.
  void analyze_pattern(const Matrix& a);
  //! Numeric factorization of `a`, which has the pattern given to analyze_pattern (only the values
  //! may differ). Returns false when `a` is not (numerically) positive definite.
  bool factorize(const Matrix& a);
  //! A flag `factorize` polls before each supernode and `analyze_pattern` in its symbolic
  //! factorization (core/cancel.h): once it is set, `factorize` stops and returns false,
  //! `analyze_pattern` throws Cancelled (and leaves the solver not analyzed). Null: never.
  void set_cancel(const std::atomic<bool>* flag) { cancel_ = flag; }
  //! A^-1 b after a successful factorize.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;

  bool analyzed() const { return analyzed_; }
  std::size_t n() const { return perm_.size(); }
  std::size_t factor_nonzeros() const;  //!< stored entries of L (diagonal blocks in full)
  std::size_t supernodes() const { return first_.empty() ? 0 : first_.size() - 1; }

 private:
  //! Supernode s covers the permuted columns [first_[s], first_[s + 1]); its block has
  //! rows_[row_begin_[s] ..] rows: its own columns, then the rows below (sorted), column-major
  //! at value_begin_[s] with leading dimension = its row count.
  const std::atomic<bool>* cancel_ = nullptr;
  std::vector<int> first_;
  std::vector<int> row_begin_;
  std::vector<int> rows_;
  std::vector<std::size_t> value_begin_;
  std::vector<int> snode_;  //!< permuted column -> its supernode
  std::vector<int> parent_;  //!< supernode -> its parent in the elimination tree, -1 at a root
  std::vector<int> children_;  //!< supernode -> its number of children
  //! Supernode t receives updates from (source, q0, q1): the source's below rows [q0, q1) are
  //! columns of t, listed for t at update_begin_[t] ... in ascending source order.
  struct Update {
    int source, q0, q1;
  };
  std::vector<int> update_begin_;
  std::vector<Update> updates_;
  std::vector<int> perm_;         //!< original index -> permuted
  std::vector<std::size_t> dest_;  //!< per stored lower entry of a (in storage order): its place in values_, or npos
  std::vector<double> values_;
  bool analyzed_ = false;
  bool factorized_ = false;

  //! Factors supernode t (its updates from the supernodes below it, which are done, then its dense
  //! block); false when its diagonal block is not positive definite. `position` (n entries) and
  //! `product` are scratch.
  bool factor_supernode(std::size_t t, std::vector<int>& position, Eigen::MatrixXd& product);
};

}  // namespace meshfit
