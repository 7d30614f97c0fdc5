# The installed package: the `meshfit` tool, the Python module, the library's modules and headers, the exported CMake
# package (find_package(meshfit) gives meshfit::meshfit) and the editor's page. Every path below is
# relative to the install prefix, so that a moved prefix keeps working.
#
# meshfit_package_dependency(<find_package arguments> TARGETS <regex>) names a package whose
# imported targets (the names matching <regex> whole) the library's modules may link.
# meshfitConfig.cmake finds it (find_dependency with those arguments) before it imports the
# modules, when a module links one of them; a package none links is left out. Configuring fails
# when a module links an imported target that no such call covers. A package found through a Find
# module of cmake/ needs that module installed beside meshfitConfig.cmake too, and the config to put
# its own folder on CMAKE_MODULE_PATH while it finds its dependencies.
include_guard(GLOBAL)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

function(meshfit_package_dependency)
  cmake_parse_arguments(ARG "" "TARGETS" "" ${ARGN})
  if(NOT ARG_TARGETS OR NOT ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "meshfit_package_dependency(<find_package arguments> TARGETS <regex>): ${ARGN}")
  endif()
  list(JOIN ARG_UNPARSED_ARGUMENTS " " arguments)
  set_property(GLOBAL APPEND PROPERTY MESHFIT_PACKAGE_DEPENDENCIES "${arguments}")
  set_property(GLOBAL APPEND PROPERTY MESHFIT_PACKAGE_TARGETS "${ARG_TARGETS}")
endfunction()

#! The find_dependency calls for the imported targets `modules` link, in the order declared, in `out`.
function(meshfit_find_dependencies out modules)
  get_property(dependencies GLOBAL PROPERTY MESHFIT_PACKAGE_DEPENDENCIES)
  get_property(patterns GLOBAL PROPERTY MESHFIT_PACKAGE_TARGETS)
  set(used "")
  foreach(module IN LISTS modules)
    get_target_property(links ${module} LINK_LIBRARIES)
    get_target_property(interface_links ${module} INTERFACE_LINK_LIBRARIES)
    foreach(item IN LISTS links interface_links)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
      if(NOT TARGET "${item}")
        continue()  # a module of this project, a library path, a generator expression
      endif()
      get_target_property(imported "${item}" IMPORTED)
      if(NOT imported)
        continue()
      endif()
      set(covered FALSE)
      foreach(dependency pattern IN ZIP_LISTS dependencies patterns)
        if(item MATCHES "^(${pattern})$")
          list(APPEND used "${dependency}")
          set(covered TRUE)
          break()
        endif()
      endforeach()
      if(NOT covered)
        message(FATAL_ERROR "${module} links ${item}, which no meshfit_package_dependency(... TARGETS ...) covers: "
                            "an installed meshfit's consumers would not find it")
      endif()
    endforeach()
  endforeach()
  set(text "")
  foreach(dependency IN LISTS dependencies)
    if(dependency IN_LIST used)
      string(APPEND text "find_dependency(${dependency})\n")
    endif()
  endforeach()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# Where the Python module goes, relative to the prefix: Debian's layout, which /usr/bin/python3
# searches under /usr and /usr/local.
set(MESHFIT_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "Python module folder, relative to the install prefix")
set(MESHFIT_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/meshfit)
# Where the installed tool looks for its page: <prefix>/<this> is <bin>/../<this> (web_assets.cpp).
set(MESHFIT_WEB_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/meshfit/web)

#! Installs everything; called once all targets exist.
function(meshfit_install)
  install(TARGETS meshfit_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  if(TARGET meshfit_python)
    install(TARGETS meshfit_python LIBRARY DESTINATION ${MESHFIT_PYTHON_INSTALL_DIR})
  endif()

  get_property(modules GLOBAL PROPERTY MESHFIT_MODULES)
  install(TARGETS meshfit ${modules} EXPORT meshfitTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/meshfit/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/meshfit
          FILES_MATCHING PATTERN "*.h")
  install(EXPORT meshfitTargets NAMESPACE meshfit:: DESTINATION ${MESHFIT_CMAKE_INSTALL_DIR})

  meshfit_find_dependencies(MESHFIT_FIND_DEPENDENCIES "${modules}")
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/meshfitConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/meshfitConfig.cmake
                                INSTALL_DESTINATION ${MESHFIT_CMAKE_INSTALL_DIR})
  # 0.x: a minor version may break the API.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/meshfitConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/meshfitConfig.cmake ${PROJECT_BINARY_DIR}/meshfitConfigVersion.cmake
          DESTINATION ${MESHFIT_CMAKE_INSTALL_DIR})

  # The page: the files WebAssets::load reads, at the same paths under the web folder (three.js
  # as npm installed it into web/node_modules, with its licence).
  set(web ${PROJECT_SOURCE_DIR}/web)
  install(FILES ${web}/index.html DESTINATION ${MESHFIT_WEB_INSTALL_DIR})
  install(DIRECTORY ${web}/src/ DESTINATION ${MESHFIT_WEB_INSTALL_DIR}/src)
  install(FILES ${web}/node_modules/three/LICENSE DESTINATION ${MESHFIT_WEB_INSTALL_DIR}/node_modules/three)
  install(FILES ${web}/node_modules/three/build/three.module.js
          DESTINATION ${MESHFIT_WEB_INSTALL_DIR}/node_modules/three/build)
  install(FILES ${web}/node_modules/three/examples/jsm/controls/OrbitControls.js
          DESTINATION ${MESHFIT_WEB_INSTALL_DIR}/node_modules/three/examples/jsm/controls)

  install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
endfunction()
