cmake_minimum_required(VERSION 3.25)
project(meshfit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" MESHFIT_TOP_LEVEL)
option(MESHFIT_BUILD_TESTS "Build the tests" ${MESHFIT_TOP_LEVEL})
option(MESHFIT_BUILD_BENCHMARKS "Build the benchmarks" ${MESHFIT_TOP_LEVEL})
option(MESHFIT_BUILD_EXAMPLES "Build the examples" ${MESHFIT_TOP_LEVEL})
option(MESHFIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MESHFIT_BUILD_PYTHON "Build the Python module (python/; never in a sanitizer build)" ${MESHFIT_TOP_LEVEL})
if(MESHFIT_SANITIZE)
  set(MESHFIT_BUILD_PYTHON OFF)  # an instrumented module would need the sanitizer runtimes preloaded into Python
endif()
set(MESHFIT_CORPUS_DIR "" CACHE PATH
    "Folder holding the dev corpus (filled by scripts/setup); empty: the one scripts/corpus-dir prints")
if(NOT MESHFIT_CORPUS_DIR)
  # Asked at every configure, so that the tests read the folder scripts/setup filled.
  execute_process(COMMAND ${PROJECT_SOURCE_DIR}/scripts/corpus-dir OUTPUT_VARIABLE MESHFIT_CORPUS_DIR
                  OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
endif()

include(cmake/package.cmake)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
# Debian's OpenCASCADE config wants all modules or none; its targets carry no include directories.
find_package(OpenCASCADE REQUIRED CONFIG)
# The packages whose targets the library's modules may link, found again by an installed meshfit's
# consumers when a module links them (cmake/package.cmake).
meshfit_package_dependency(Eigen3 3.4 CONFIG TARGETS Eigen3::Eigen)
meshfit_package_dependency(TBB CONFIG TARGETS TBB::.*)
meshfit_package_dependency(nlohmann_json 3.10 CONFIG TARGETS nlohmann_json::nlohmann_json)
meshfit_package_dependency(OpenCASCADE CONFIG TARGETS TK.*)
# SuiteSparse 7's CMake packages (Debian 12's SuiteSparse 5 has none: its libraries are linked by path).
meshfit_package_dependency(CHOLMOD CONFIG TARGETS SuiteSparse::CHOLMOD)
meshfit_package_dependency(UMFPACK CONFIG TARGETS SuiteSparse::UMFPACK)

# Flags every meshfit target gets.
add_library(meshfit_options INTERFACE)
target_compile_options(meshfit_options INTERFACE -Wall -Wextra -Wshadow -Wpedantic)
if(MESHFIT_SANITIZE)
  target_compile_options(meshfit_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                   -fno-sanitize-recover=undefined)
  target_link_options(meshfit_options INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(src/meshfit)
add_subdirectory(src/viewer)
add_subdirectory(src/cli)
if(MESHFIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
meshfit_install()

if(MESHFIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  add_subdirectory(tests)
endif()
if(MESHFIT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED CONFIG)
  find_package(OpenMesh REQUIRED CONFIG)  # Loop subdivision of the benchmarks' large meshes only
  add_subdirectory(benchmarks)
endif()
if(MESHFIT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
