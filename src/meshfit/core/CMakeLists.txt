meshfit_module(core
  SOURCES error.cpp allocator.cpp atomic_file.cpp text_file.cpp json_file.cpp palette.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)

# The programs' replacement of operator new (huge pages for large blocks): linked into executables
# only, never into the library (see huge_pages.cpp).
add_library(meshfit_huge_pages OBJECT huge_pages.cpp)
target_link_libraries(meshfit_huge_pages PRIVATE meshfit_options)
target_include_directories(meshfit_huge_pages PUBLIC ${PROJECT_SOURCE_DIR}/src)
