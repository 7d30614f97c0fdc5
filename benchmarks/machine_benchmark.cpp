// Probes of the machine itself, to run beside the fit's benchmarks when their figures move: on
// this project's VMs the one-core issue 6 fit moves between 23-24 and 29-33 ms from one minute to
// the next while the cores' speed stays within a few per cent, and the slow minutes are those in
// which memory beyond L2 misses the VM's small, shared share of L3 (docs/performance.md, the tenth
// session's round). Run e.g.
//   meshfit_benchmarks --benchmark_filter='BM_machine|BM_fit_patches/m:141/param:1$'
// and compare the chase over 4 MiB (the same walk measured 17.5-31 ns a step there when L3 held it,
// 45-140 ns when it did not) with the fit in the same minute; the multiply-add probe should stay put.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

namespace {

//! A dependent walk through `KiB` of memory, one step per 64-byte line in a random cyclic order
//! (so that neither the prefetchers nor the line's other words help): the latency of the level of
//! the memory hierarchy that holds that much. Counter `per_step` (time a step).
void BM_machine_chase(benchmark::State& state) {
  constexpr std::size_t line = 64 / sizeof(std::uint64_t);
  const auto n = static_cast<std::size_t>(state.range(0)) * 1024 / 64;
  std::vector<std::uint64_t> next(n * line);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937 rng(1);
  std::shuffle(order.begin() + 1, order.end(), rng);
  for (std::size_t i = 0; i < n; ++i) next[order[i] * line] = order[(i + 1) % n] * line;
  std::uint64_t at = 0;
  for (std::size_t i = 0; i < n; ++i) at = next[at];  // every line once: the walk's memory resident
  constexpr std::int64_t steps = 1 << 20;
  for (auto _ : state) {
    for (std::int64_t s = 0; s < steps; ++s) at = next[at];
    benchmark::DoNotOptimize(at);
  }
  // The benchmark's own time over the steps (the inverse of a rate): seconds a step.
  state.counters["per_step"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_machine_chase)->Arg(256)->Arg(1024)->Arg(2048)->Arg(4096)->Arg(8192)->Arg(16384)->Unit(benchmark::kMillisecond);

//! Twelve independent multiply-add chains in registers: the core's arithmetic throughput, which
//! memory does not touch. Counter `flops`, per second.
void BM_machine_multiply_add(benchmark::State& state) {
  constexpr int chains = 12;
  constexpr std::int64_t steps = 1 << 22;
  double x[chains];
  for (int k = 0; k < chains; ++k) x[k] = 1.0 + 1e-3 * k;
  const double m = 0.9999999, a = 1e-9;
  for (auto _ : state) {
    for (std::int64_t s = 0; s < steps; ++s) {
#pragma GCC unroll 12
      for (int k = 0; k < chains; ++k) x[k] = x[k] * m + a;
    }
    benchmark::DoNotOptimize(x);
  }
  state.counters["flops"] = benchmark::Counter(static_cast<double>(state.iterations() * steps * chains * 2), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_machine_multiply_add)->Unit(benchmark::kMillisecond);

}  // namespace
