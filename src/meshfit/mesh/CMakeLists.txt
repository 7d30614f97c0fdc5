meshfit_module(mesh
  SOURCES
    polygon_soup.cpp
    surface_mesh.cpp
    build_mesh.cpp
    triangulate_polygon.cpp
    topology.cpp
    mesh_info.cpp
    shapes.cpp
    load_mesh.cpp
  DEPS meshfit_core)
