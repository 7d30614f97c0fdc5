meshfit_module(export
  SOURCES
    detail/occt_shape.cpp
    brep_shape.cpp
    build_brep.cpp
    write_cad.cpp
    read_cad.cpp
    deviation_ply.cpp
    network_obj.cpp
    network_json.cpp
    export_network.cpp
  DEPS meshfit_fit meshfit_mesh meshfit_spline nlohmann_json::nlohmann_json TBB::tbb)
target_include_directories(meshfit_export SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(meshfit_export PRIVATE
  TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKShHealing TKMesh TKXSBase TKSTEP TKIGES)
target_compile_definitions(meshfit_export PRIVATE MESHFIT_VERSION="${PROJECT_VERSION}")
