# One executable with every benchmark; run `build/benchmarks/meshfit_benchmarks --help`.
add_executable(meshfit_benchmarks
  build_mesh_benchmark.cpp
  read_mesh_benchmark.cpp
  tiles_benchmark.cpp
  layout_benchmark.cpp
  quadrangulate_benchmark.cpp
  edit_benchmark.cpp
  benchmark_meshes.cpp
  spline_benchmark.cpp
  fit_benchmark.cpp
  export_benchmark.cpp
  # The fit tests' hand-built patch networks (grids of patches) for the fit and export benchmarks.
  ${PROJECT_SOURCE_DIR}/tests/fit/fit_test_meshes.cpp)
target_link_libraries(meshfit_benchmarks PRIVATE meshfit benchmark::benchmark_main meshfit_options)
target_include_directories(meshfit_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests/fit)
target_compile_definitions(meshfit_benchmarks PRIVATE MESHFIT_CORPUS_DIR="${MESHFIT_CORPUS_DIR}")
