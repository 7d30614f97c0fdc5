# The installed package, moved to another prefix: a consumer builds against it with
# find_package(meshfit), and its `meshfit view` serves its own copy of the page.
set(link_flags "")
if(MESHFIT_SANITIZE)
  set(link_flags -fsanitize=address,undefined)
endif()
add_test(NAME Install.moved_prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 "${CMAKE_COMMAND}" "${CMAKE_GENERATOR}" "${CMAKE_CXX_COMPILER}" "${link_flags}")
set_tests_properties(Install.moved_prefix PROPERTIES LABELS install TIMEOUT 600 ENVIRONMENT "${MESHFIT_LSAN_OPTIONS}")
