meshfit_test(cut_mesh_test SOURCES cut_mesh_test.cpp)
