# The libFuzzer harnesses (docs/fuzzing.md), a project of their own: scripts/fuzz configures it with
# clang into build-fuzz/. The library is added below EXCLUDE_FROM_ALL, so only the modules the
# harnesses link are built, all of them instrumented for coverage and checked by AddressSanitizer and
# UndefinedBehaviorSanitizer (any UB report stops the run, as a crash does).
cmake_minimum_required(VERSION 3.25)
project(meshfit_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(sanitizers address,undefined)
string(APPEND CMAKE_CXX_FLAGS " -fsanitize=fuzzer-no-link,${sanitizers} -fno-sanitize-recover=all -fno-omit-frame-pointer")

add_subdirectory(.. meshfit EXCLUDE_FROM_ALL)
# The fitting and export modules are linked by the API harness (the viewer calls them) but never run
# by it (fits are skipped, so nothing is exported): built fast, unoptimized and unchecked, they keep
# the cold build small.
foreach(linked_only meshfit_spline meshfit_fit meshfit_export)
  target_compile_options(${linked_only} PRIVATE -O0 -g0 -fno-sanitize=all)
endforeach()

add_library(meshfit_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(meshfit_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshfit_fuzz_support PUBLIC meshfit_layout)

set(MESHFIT_FUZZERS "")
#! meshfit_fuzzer(NAME SOURCE DEPS targets... [DEFINES definitions...])
function(meshfit_fuzzer name source)
  cmake_parse_arguments(ARG "" "" "DEPS;DEFINES" ${ARGN})
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPS})
  target_compile_definitions(fuzz_${name} PRIVATE ${ARG_DEFINES})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${sanitizers})
  set(MESHFIT_FUZZERS ${MESHFIT_FUZZERS} fuzz_${name} PARENT_SCOPE)
endfunction()

# One per mesh reader: the same source, the format fixed at compile time.
foreach(format obj off ply_ascii ply_binary stl_ascii stl_binary)
  meshfit_fuzzer(${format} mesh_reader_fuzzer.cpp DEPS meshfit_mesh DEFINES MESHFIT_FUZZ_FORMAT_${format})
endforeach()
meshfit_fuzzer(corners corners_fuzzer.cpp DEPS meshfit_fuzz_support)
meshfit_fuzzer(layout_json layout_json_fuzzer.cpp DEPS meshfit_fuzz_support)
meshfit_fuzzer(edit_script edit_script_fuzzer.cpp DEPS meshfit_fuzz_support)
meshfit_fuzzer(view_api view_api_fuzzer.cpp DEPS meshfit_fuzz_support meshfit_viewer)

# The seed corpora of the harnesses, made from meshes, layouts and requests made in code.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE meshfit_fuzz_support)
target_link_options(fuzz_make_seeds PRIVATE -fsanitize=${sanitizers})

add_custom_target(fuzzers DEPENDS ${MESHFIT_FUZZERS} fuzz_make_seeds)
