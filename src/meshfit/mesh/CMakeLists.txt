meshfit_module(mesh
  SOURCES
    polygon_soup.cpp
    read_mesh.cpp
    read_obj.cpp
    read_off.cpp
    read_ply.cpp
    read_stl.cpp
    write_mesh.cpp
    surface_mesh.cpp
    build_mesh.cpp
    triangulate_polygon.cpp
    topology.cpp
    mesh_info.cpp
    shapes.cpp
    load_mesh.cpp
    subdivide.cpp
  DEPS meshfit_core OpenMeshCore OpenMeshTools)
