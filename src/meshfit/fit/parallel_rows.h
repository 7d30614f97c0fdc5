#pragma once
//! \file
//! Internal to the fit module: a compressed row-major sparse matrix whose rows are built in
//! parallel (the mean-value matrix, the multigrid prolongation).

#include <algorithm>
#include <cstddef>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace meshfit::detail {

//! Fills the rows of `m` (compressed, row-major, its size set) in parallel: row i goes first into
//! its slot [slot[i], slot[i + 1]) of the value storage, then the rows are moved together in order,
//! so the result does not depend on the thread count. `make_fill()` is called once per chunk of
//! rows and returns the chunk's fill(i, inner, value), which writes row i's entries (sorted by
//! column) from the given pointers and returns their count, at most slot[i + 1] - slot[i]; its
//! scratch memory is the chunk's own. Isolated: a thread waiting for the other chunks runs no
//! outside task (which could reuse the caller's per-thread memory).
template <class SparseMatrix, class MakeFill>
void fill_rows_in_parallel(SparseMatrix& m, const std::vector<int>& slot, MakeFill make_fill) {
  const std::size_t n = slot.size() - 1;
  m.resizeNonZeros(slot.back());
  int* outer = m.outerIndexPtr();
  int* inner = m.innerIndexPtr();
  double* value = m.valuePtr();
  std::vector<int> count(n);
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& rows) {
      auto fill = make_fill();
      for (std::size_t i = rows.begin(); i != rows.end(); ++i) {
        const auto at = static_cast<std::size_t>(slot[i]);
        count[i] = fill(i, inner + at, value + at);
      }
    });
  });
  int nnz = 0;
  outer[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::copy_n(inner + slot[i], count[i], inner + nnz);
    std::copy_n(value + slot[i], count[i], value + nnz);
    nnz += count[i];
    outer[i + 1] = nnz;
  }
  m.resizeNonZeros(nnz);
}

}  // namespace meshfit::detail
