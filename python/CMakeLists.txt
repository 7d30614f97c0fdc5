# The Python module `meshfit` (pybind11, one translation unit), built into <build>/python so that
# PYTHONPATH=<build>/python finds it, for Debian's /usr/bin/python3 unless Python3_EXECUTABLE says
# otherwise; installed by cmake/package.cmake. Its tests are pytest files, one ctest entry per test.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)

pybind11_add_module(meshfit_python MODULE NO_EXTRAS meshfit_module.cpp)
set_target_properties(meshfit_python PROPERTIES OUTPUT_NAME meshfit LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(meshfit_python PRIVATE meshfit_pipeline meshfit_options)

if(MESHFIT_BUILD_TESTS)
  enable_testing()  # this folder is added before the top level enables testing for tests/
  # One ctest entry per test function (`def test_...` at the start of a line) of each file.
  set(environment "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "MESHFIT_EXE=$<TARGET_FILE:meshfit_cli>"
                  "MESHFIT_CORPUS_DIR=${MESHFIT_CORPUS_DIR}")
  foreach(file test_meshfit.py)
    set(path ${CMAKE_CURRENT_SOURCE_DIR}/tests/${file})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
    file(STRINGS ${path} lines REGEX "^def test_[A-Za-z0-9_]*\\(")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^def (test_[A-Za-z0-9_]*)\\(.*$" "\\1" name "${line}")
      add_test(NAME Python.${name}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider "${path}::${name}")
      set_tests_properties(Python.${name} PROPERTIES LABELS python ENVIRONMENT "${environment}" TIMEOUT 300)
    endforeach()
  endforeach()
  add_test(NAME Python.example_fit_mesh
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/fit_mesh.py ${MESHFIT_CORPUS_DIR}/blobby.off
                   ${CMAKE_CURRENT_BINARY_DIR}/example_blobby.step)
  set_tests_properties(Python.example_fit_mesh PROPERTIES LABELS python ENVIRONMENT "${environment}" TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "patches of [0-9]+x[0-9]+ control points.*written")
endif()
