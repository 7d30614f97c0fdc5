meshfit_module(layout
  SOURCES
    patch_layout.cpp
    validate_layout.cpp
    layout_json.cpp
    rough_layout.cpp
    segment_layout.cpp
    edit_transaction.cpp
    detail/disk_embedding.cpp
    detail/patch_surgery.cpp
    merge_patches.cpp
    split_patch.cpp
    quadrangulate.cpp
  DEPS meshfit_segmentation nlohmann_json::nlohmann_json)
