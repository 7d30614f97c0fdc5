# Checks of written CAD files that other test folders can call (see export_check.h).
add_library(meshfit_export_check STATIC export_check.cpp)
target_include_directories(meshfit_export_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshfit_export_check PUBLIC meshfit meshfit_test_support meshfit_fit_test_meshes GTest::gtest PRIVATE meshfit_options)

meshfit_test(build_brep_test SOURCES build_brep_test.cpp DEPS meshfit_export_check)
meshfit_test(write_cad_test SOURCES write_cad_test.cpp DEPS meshfit_export_check TBB::tbb)
meshfit_test(deviation_test SOURCES deviation_test.cpp DEPS meshfit_export_check TBB::tbb)
meshfit_test(network_obj_test SOURCES network_obj_test.cpp DEPS meshfit_export_check)
meshfit_test(network_json_test SOURCES network_json_test.cpp DEPS meshfit_export_check nlohmann_json::nlohmann_json)
meshfit_test(export_network_test SOURCES export_network_test.cpp DEPS meshfit_export_check)
meshfit_test(export_corpus_test SOURCES export_corpus_test.cpp DEPS meshfit_export_check LABELS corpus)
