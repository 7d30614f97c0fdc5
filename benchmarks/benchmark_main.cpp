// The benchmarks' main: Google Benchmark's, after the process settings of the `meshfit` program
// (keep_freed_memory), so that a benchmark's loop allocates as the CLI and the editor's server do.

#include <benchmark/benchmark.h>

#include "meshfit/core/allocator.h"

int main(int argc, char** argv) {
  meshfit::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
