meshfit_module(segmentation
  SOURCES
    dual_graph.cpp
    corners.cpp
    creases.cpp
    grow_tiles.cpp
    segment_tiles.cpp
    validate_tiles.cpp
  DEPS meshfit_mesh nlohmann_json::nlohmann_json)
