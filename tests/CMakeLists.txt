include(GoogleTest)

# LeakSanitizer's options for every test and the CLI runs they start (sanitizer builds): the
# suppressions below, and no "Suppressions used" summary, which would land in the stderr that the
# CLI tests read.
set(MESHFIT_LSAN_OPTIONS "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/support/lsan_suppressions.txt:print_suppressions=0")

add_library(meshfit_test_support STATIC support/test_support.cpp)
target_include_directories(meshfit_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshfit_test_support PUBLIC meshfit GTest::gtest PRIVATE meshfit_options)
target_compile_definitions(meshfit_test_support PRIVATE
  MESHFIT_EXE="$<TARGET_FILE:meshfit_cli>"
  MESHFIT_CORPUS_DIR="${MESHFIT_CORPUS_DIR}")
add_dependencies(meshfit_test_support meshfit_cli)

# The independent check of written CAD files (support/cad_checker.h): OpenCASCADE's readers and
# projections, no meshfit fitting or export code.
add_library(meshfit_cad_checker STATIC support/cad_checker.cpp support/fit_check.cpp)
target_include_directories(meshfit_cad_checker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(meshfit_cad_checker SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(meshfit_cad_checker PUBLIC meshfit_mesh GTest::gtest nlohmann_json::nlohmann_json PRIVATE meshfit_options
  TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKShHealing TKXSBase TKSTEP TKIGES)

# CAD meshes made in code (support/cad_meshes.h): OpenCASCADE solids tessellated by BRepMesh.
add_library(meshfit_cad_meshes STATIC support/cad_meshes.cpp)
target_include_directories(meshfit_cad_meshes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(meshfit_cad_meshes SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(meshfit_cad_meshes PRIVATE meshfit_options
  TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKPrim TKBO TKFillet TKOffset TKMesh TKShHealing)

# The hand-built patch networks of the fit tests, for other test folders too.
add_library(meshfit_fit_test_meshes STATIC fit/fit_test_meshes.cpp)
target_include_directories(meshfit_fit_test_meshes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fit)
target_link_libraries(meshfit_fit_test_meshes PUBLIC meshfit PRIVATE meshfit_options)

#! meshfit_test(NAME SOURCES file.cpp... [LABELS label...] [DEPS target...])
#! One executable per test source, one ctest entry per TEST.
function(meshfit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE meshfit meshfit_test_support GTest::gtest_main ${ARG_DEPS} meshfit_options)
  set(properties ENVIRONMENT "${MESHFIT_LSAN_OPTIONS}")
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES ${properties})
endfunction()

add_subdirectory(core)
add_subdirectory(mesh)
add_subdirectory(segmentation)
add_subdirectory(spline)
add_subdirectory(layout)
add_subdirectory(fit)
add_subdirectory(export)
add_subdirectory(cli)
add_subdirectory(corpus)
add_subdirectory(view)
add_subdirectory(install)
