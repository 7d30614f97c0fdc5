#pragma once
//! \file
//! Internal to the fit module: a compressed row-major sparse matrix whose rows are built in
//! parallel (the mean-value matrix, the multigrid prolongation).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "meshfit/core/assert.h"

namespace meshfit::detail {

//! Fills the rows of `m` (compressed, row-major, its size set) in parallel: `slot` bounds the rows'
//! sizes (row i has at most slot[i + 1] - slot[i] entries). The rows go in fixed chunks of
//! `rows_per_chunk`, each chunk's rows packed into its own buffer; then the row starts are summed and
//! each chunk's buffer is copied into place, again in parallel, so the result does not depend on the
//! thread count (and no row is moved one at a time). `make_fill()` is called once per chunk and
//! returns the chunk's fill(i, inner, value), which writes row i's entries (sorted by column) from the
//! given pointers and returns their count, at most the bound; its scratch memory is the chunk's own.
//! Isolated: a thread waiting for the other chunks runs no outside task (which could reuse the
//! caller's per-thread memory).
template <class SparseMatrix, class MakeFill>
void fill_rows_in_parallel(SparseMatrix& m, const std::vector<int>& slot, MakeFill make_fill) {
  constexpr std::size_t rows_per_chunk = 1024;
  const std::size_t n = slot.size() - 1;
  const std::size_t n_chunks = (n + rows_per_chunk - 1) / rows_per_chunk;
  struct Chunk {
    std::unique_ptr<int[]> inner;  // uninitialized: written before read
    std::unique_ptr<double[]> value;
  };
  std::vector<Chunk> chunks(n_chunks);
  int* outer = m.outerIndexPtr();
  auto rows_of = [&](std::size_t c) { return std::pair{c * rows_per_chunk, std::min(n, (c + 1) * rows_per_chunk)}; };
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(std::size_t{0}, n_chunks, [&](std::size_t c) {
      auto fill = make_fill();
      const auto [first, last] = rows_of(c);
      const auto bound = static_cast<std::size_t>(slot[last] - slot[first]);
      Chunk& ch = chunks[c];
      ch.inner.reset(new int[bound]);
      ch.value.reset(new double[bound]);
      int used = 0;
      for (std::size_t i = first; i != last; ++i) {
        const int count = fill(i, ch.inner.get() + used, ch.value.get() + used);
        outer[i + 1] = count;  // the row's size until the starts are summed
        used += count;
      }
    });
  });
  outer[0] = 0;
  for (std::size_t i = 0; i < n; ++i) outer[i + 1] += outer[i];
  m.resizeNonZeros(outer[n]);
  int* inner = m.innerIndexPtr();
  double* value = m.valuePtr();
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(std::size_t{0}, n_chunks, [&](std::size_t c) {
      const auto [first, last] = rows_of(c);
      const int begin = outer[first], size = outer[last] - begin;
      std::copy_n(chunks[c].inner.get(), size, inner + begin);
      std::copy_n(chunks[c].value.get(), size, value + begin);
    });
  });
}

//! Fills the rows of `m` (compressed, row-major, its size set) in parallel when each row's size is
//! known: `size[i]` entries for row i. The row starts are summed first, and then each row is written
//! straight into its place by fill(i, inner, value) (from make_fill(), once per chunk of
//! `rows_per_chunk`), which must return size[i]: no chunk buffers and no copy, so that a fresh
//! process touches the matrix's memory once. Isolated, as fill_rows_in_parallel.
template <class SparseMatrix, class MakeFill>
void fill_rows_in_place(SparseMatrix& m, const std::vector<int>& size, MakeFill make_fill) {
  constexpr std::size_t rows_per_chunk = 1024;
  const std::size_t n = size.size();
  int* outer = m.outerIndexPtr();
  outer[0] = 0;
  for (std::size_t i = 0; i < n; ++i) outer[i + 1] = outer[i] + size[i];
  m.resizeNonZeros(outer[n]);
  int* inner = m.innerIndexPtr();
  auto* value = m.valuePtr();
  std::atomic<bool> ok = true;
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(std::size_t{0}, (n + rows_per_chunk - 1) / rows_per_chunk, [&](std::size_t c) {
      auto fill = make_fill();
      for (std::size_t i = c * rows_per_chunk, last = std::min(n, (c + 1) * rows_per_chunk); i != last; ++i)
        if (fill(i, inner + outer[i], value + outer[i]) != size[i]) ok.store(false, std::memory_order_relaxed);
    });
  });
  MESHFIT_ENSURE(ok.load(), "each row filled in place has the size given for it");
}

}  // namespace meshfit::detail
