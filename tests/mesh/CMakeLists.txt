meshfit_test(surface_mesh_test SOURCES surface_mesh_test.cpp)
meshfit_test(build_mesh_test SOURCES build_mesh_test.cpp)
meshfit_test(shapes_test SOURCES shapes_test.cpp)
meshfit_test(corpus_topology_test SOURCES corpus_topology_test.cpp LABELS corpus)
