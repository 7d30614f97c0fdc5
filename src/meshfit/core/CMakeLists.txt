meshfit_module(core
  SOURCES error.cpp atomic_file.cpp text_file.cpp json_file.cpp palette.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
