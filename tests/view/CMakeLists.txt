meshfit_test(view_session_test SOURCES view_session_test.cpp DEPS meshfit_viewer)
meshfit_test(view_api_test SOURCES view_api_test.cpp array_bundle_test.cpp DEPS meshfit_viewer)
meshfit_test(view_server_test SOURCES view_server_test.cpp DEPS meshfit_viewer PkgConfig::HTTPLIB)
meshfit_test(view_ops_test SOURCES view_ops_test.cpp DEPS meshfit_viewer)
meshfit_test(view_api_concurrency_test SOURCES view_api_concurrency_test.cpp DEPS meshfit_viewer)
meshfit_test(view_fit_test SOURCES view_fit_test.cpp DEPS meshfit_viewer)
meshfit_test(view_fit_job_test SOURCES view_fit_job_test.cpp DEPS meshfit_viewer)
meshfit_test(view_fit_corpus_test SOURCES view_fit_corpus_test.cpp DEPS meshfit_viewer meshfit_cad_checker LABELS corpus)
meshfit_test(view_cli_parity_test SOURCES view_cli_parity_test.cpp DEPS meshfit_viewer LABELS corpus)
meshfit_test(view_command_test SOURCES view_command_test.cpp DEPS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)

# The read-back check of a downloaded STEP file, run by the browser test.
add_executable(view_cad_check view_cad_check.cpp)
target_link_libraries(view_cad_check PRIVATE meshfit nlohmann_json::nlohmann_json meshfit_options)

# The page in a real browser (Debian's chromium, playwright-core from web/node_modules; both put
# there by scripts/setup). Missing pieces fail the test with what to run, they never skip it.
find_program(MESHFIT_NODE node)
if(MESHFIT_NODE)
  add_test(NAME view_browser_test
           COMMAND ${MESHFIT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/view_browser_test.mjs
                   --meshfit $<TARGET_FILE:meshfit_cli> --cad-check $<TARGET_FILE:view_cad_check> --web ${PROJECT_SOURCE_DIR}/web
                   --mesh ${MESHFIT_CORPUS_DIR}/fandisk.off --screenshot ${CMAKE_CURRENT_BINARY_DIR}/view_browser_test.png)
else()
  add_test(NAME view_browser_test COMMAND sh -c "echo 'view_browser_test: node not found: run scripts/setup (installs nodejs and npm)' >&2; exit 1")
endif()
set_tests_properties(view_browser_test PROPERTIES LABELS "browser;corpus" TIMEOUT 480 ENVIRONMENT "${MESHFIT_LSAN_OPTIONS}")
meshfit_test(view_api_bad_request_test SOURCES view_api_bad_request_test.cpp DEPS meshfit_viewer PkgConfig::HTTPLIB)
