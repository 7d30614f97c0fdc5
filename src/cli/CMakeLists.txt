add_executable(meshfit_cli main.cpp cli_common.cpp cmd_info.cpp cmd_segment.cpp cmd_edit.cpp cmd_fit.cpp progress.cpp cmd_view.cpp cmd_render.cpp render_scene.cpp)
set_target_properties(meshfit_cli PROPERTIES OUTPUT_NAME meshfit RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(meshfit_cli PRIVATE meshfit meshfit_viewer TBB::tbb CLI11::CLI11 nlohmann_json::nlohmann_json meshfit_options)
target_compile_definitions(meshfit_cli PRIVATE MESHFIT_VERSION="${PROJECT_VERSION}")
