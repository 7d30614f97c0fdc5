meshfit_module(segmentation
  SOURCES
    cut_mesh.cpp
  DEPS meshfit_mesh)
