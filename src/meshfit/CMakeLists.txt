# One target per module; `meshfit` links them all. Every module is installed and exported
# (cmake/install.cmake) as meshfit::<module>, the name its alias has in this tree.
function(meshfit_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(meshfit_${name} STATIC ${ARG_SOURCES})
  add_library(meshfit::${name} ALIAS meshfit_${name})
  set_target_properties(meshfit_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(meshfit_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(meshfit_${name} PUBLIC ${ARG_DEPS} PRIVATE $<BUILD_INTERFACE:meshfit_options>)
  if(MESHFIT_BUILD_PYTHON)
    # The Python module links the modules into a shared object. Nothing interposes their
    # functions, so they are optimized as in an executable.
    set_target_properties(meshfit_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(meshfit_${name} PRIVATE -fno-semantic-interposition)
  endif()
  set_property(GLOBAL APPEND PROPERTY MESHFIT_MODULES meshfit_${name})
endfunction()

add_subdirectory(core)
add_subdirectory(mesh)
add_subdirectory(segmentation)
add_subdirectory(spline)
add_subdirectory(layout)
add_subdirectory(fit)
add_subdirectory(export)
add_subdirectory(pipeline)

add_library(meshfit INTERFACE)
add_library(meshfit::meshfit ALIAS meshfit)
get_property(modules GLOBAL PROPERTY MESHFIT_MODULES)
target_link_libraries(meshfit INTERFACE ${modules})
