# One executable with every benchmark; run `build/benchmarks/meshfit_benchmarks --help`.
add_executable(meshfit_benchmarks build_mesh_benchmark.cpp spline_benchmark.cpp)
target_link_libraries(meshfit_benchmarks PRIVATE meshfit benchmark::benchmark_main meshfit_options)
