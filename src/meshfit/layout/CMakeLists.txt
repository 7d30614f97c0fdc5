meshfit_module(layout
  SOURCES
    patch_layout.cpp
    validate_layout.cpp
    layout_json.cpp
    rough_layout.cpp
    segment_layout.cpp
    edit_transaction.cpp
    edit_routing.cpp
    edit_corner.cpp
    edit_curve.cpp
    edit_user_corners.cpp
    edit_script.cpp
  DEPS meshfit_segmentation nlohmann_json::nlohmann_json)
