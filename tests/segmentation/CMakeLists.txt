meshfit_test(cut_mesh_test SOURCES cut_mesh_test.cpp)
meshfit_test(plane_walk_test SOURCES plane_walk_test.cpp)
