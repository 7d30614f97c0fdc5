# The installed package, moved to another prefix: a consumer builds against it with
# find_package(meshfit), and its `meshfit view` serves its own copy of the page.
# The consumer is compiled and linked as meshfit's own programs are (a sanitizer build's libraries
# need the sanitizer runtimes, and code mixed with them its instrumentation).
get_target_property(compile_flags meshfit_options INTERFACE_COMPILE_OPTIONS)
get_target_property(link_flags meshfit_options INTERFACE_LINK_OPTIONS)
list(JOIN compile_flags " " compile_flags)
if(link_flags)
  list(JOIN link_flags " " link_flags)
else()
  set(link_flags "")
endif()
# With the Python module: the Python that imports the installed one, and where it is installed.
set(python_arguments "")
if(TARGET meshfit_python)
  set(python_arguments "${Python3_EXECUTABLE}" "${MESHFIT_PYTHON_INSTALL_DIR}")
endif()
add_test(NAME Install.moved_prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 "${CMAKE_COMMAND}" "${CMAKE_GENERATOR}" "${CMAKE_CXX_COMPILER}" "${compile_flags}" "${link_flags}" ${python_arguments})
set_tests_properties(Install.moved_prefix PROPERTIES LABELS install TIMEOUT 600 ENVIRONMENT "${MESHFIT_LSAN_OPTIONS}")
