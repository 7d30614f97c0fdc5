# The `meshfit view` server: session, JSON API, page assets and the HTTP layer (cpp-httplib).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

add_library(meshfit_viewer STATIC
  base64.cpp
  array_bundle.cpp
  view_session.cpp
  view_ops.cpp
  view_fit.cpp
  fit_job.cpp
  view_json.cpp
  view_api.cpp
  web_assets.cpp
  view_server.cpp)
target_include_directories(meshfit_viewer PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(meshfit_viewer PUBLIC meshfit nlohmann_json::nlohmann_json PRIVATE PkgConfig::HTTPLIB meshfit_options)
target_compile_definitions(meshfit_viewer PRIVATE MESHFIT_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
# Where an installed tool finds its page, relative to its own folder (default_web_dir).
file(RELATIVE_PATH web_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${MESHFIT_WEB_INSTALL_DIR})
target_compile_definitions(meshfit_viewer PRIVATE MESHFIT_WEB_FROM_BIN="${web_from_bin}")
