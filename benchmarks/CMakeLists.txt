# Loop subdivision for the benchmarks' big meshes: the only code that uses OpenMesh.
add_library(meshfit_loop_subdivide STATIC loop_subdivide.cpp)
target_include_directories(meshfit_loop_subdivide PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshfit_loop_subdivide PUBLIC meshfit_mesh PRIVATE OpenMeshCore OpenMeshTools meshfit_options)

# One executable with every benchmark; run `build/benchmarks/meshfit_benchmarks --help`.
add_executable(meshfit_benchmarks
  build_mesh_benchmark.cpp
  read_mesh_benchmark.cpp
  tiles_benchmark.cpp
  segmentation_benchmark.cpp
  layout_benchmark.cpp
  quadrangulate_benchmark.cpp
  edit_benchmark.cpp
  benchmark_meshes.cpp
  spline_benchmark.cpp
  fit_benchmark.cpp
  export_benchmark.cpp
  view_benchmark.cpp
  cad_mesh_benchmark.cpp
  # The CAD meshes made in code (OpenCASCADE solids tessellated by BRepMesh).
  ${PROJECT_SOURCE_DIR}/tests/support/cad_meshes.cpp
  # The fit tests' hand-built patch networks (grids of patches) for the fit and export benchmarks.
  ${PROJECT_SOURCE_DIR}/tests/fit/fit_test_meshes.cpp)
target_link_libraries(meshfit_benchmarks PRIVATE meshfit meshfit_viewer meshfit_loop_subdivide benchmark::benchmark_main meshfit_options)
target_include_directories(meshfit_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests/fit ${PROJECT_SOURCE_DIR}/tests/view)
# cad_meshes.cpp includes "support/cad_meshes.h" and OpenCASCADE's modelling and meshing.
target_include_directories(meshfit_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(meshfit_benchmarks SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(meshfit_benchmarks PRIVATE
  TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKPrim TKBO TKFillet TKOffset TKMesh TKShHealing)
target_compile_definitions(meshfit_benchmarks PRIVATE MESHFIT_CORPUS_DIR="${MESHFIT_CORPUS_DIR}")

# Writes Loop-subdivided meshes for scripts/scaling-report.
add_executable(meshfit_subdivide subdivide_mesh.cpp)
target_link_libraries(meshfit_subdivide PRIVATE meshfit meshfit_loop_subdivide meshfit_options)

# CI smoke run: one iteration of each small benchmark (meshes made in code, no corpus), so the
# benchmarks keep building and running; times are not checked. Google Benchmark 1.7 takes
# --benchmark_min_time in seconds: 0 stops after the first iteration.
if(MESHFIT_BUILD_TESTS)
  add_test(NAME benchmarks_smoke
           COMMAND meshfit_benchmarks
                   "--benchmark_filter=BM_BuildMesh_Grid/100$|_Icosphere/4$|BM_GrowTiles_Torus/32$|BM_Basis|BM_Surface|BM_fit_.*/50$|BM_CadMesh_.*/box-hole-coarse$"
                   --benchmark_min_time=0)
  set_tests_properties(benchmarks_smoke PROPERTIES LABELS "benchmark" TIMEOUT 120)
endif()
