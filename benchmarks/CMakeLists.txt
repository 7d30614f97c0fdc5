# One executable with every benchmark; run `build/benchmarks/meshfit_benchmarks --help`.
add_executable(meshfit_benchmarks
  build_mesh_benchmark.cpp
  read_mesh_benchmark.cpp
  tiles_benchmark.cpp
  layout_benchmark.cpp
  edit_benchmark.cpp
  benchmark_meshes.cpp
  spline_benchmark.cpp
  fit_benchmark.cpp)
target_link_libraries(meshfit_benchmarks PRIVATE meshfit benchmark::benchmark_main meshfit_options)
target_compile_definitions(meshfit_benchmarks PRIVATE MESHFIT_CORPUS_DIR="${MESHFIT_CORPUS_DIR}")
