# One target per module; `meshfit` links them all.
function(meshfit_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(meshfit_${name} STATIC ${ARG_SOURCES})
  add_library(meshfit::${name} ALIAS meshfit_${name})
  target_include_directories(meshfit_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(meshfit_${name} PUBLIC ${ARG_DEPS} PRIVATE meshfit_options)
endfunction()

add_subdirectory(core)
add_subdirectory(mesh)
add_subdirectory(segmentation)
add_subdirectory(spline)
add_subdirectory(layout)
add_subdirectory(fit)

add_library(meshfit INTERFACE)
add_library(meshfit::meshfit ALIAS meshfit)
target_link_libraries(meshfit INTERFACE meshfit_core meshfit_mesh meshfit_segmentation meshfit_spline meshfit_layout meshfit_fit)
