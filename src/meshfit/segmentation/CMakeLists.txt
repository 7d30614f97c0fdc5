meshfit_module(segmentation
  SOURCES
    cut_mesh.cpp
    plane_walk.cpp
  DEPS meshfit_mesh)
