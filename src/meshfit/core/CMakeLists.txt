meshfit_module(core
  SOURCES error.cpp atomic_file.cpp palette.cpp
  DEPS Eigen3::Eigen)
