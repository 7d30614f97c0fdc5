meshfit_test(parametrize_test SOURCES parametrize_test.cpp fit_test_meshes.cpp)
meshfit_test(patch_fitter_test SOURCES patch_fitter_test.cpp fit_test_meshes.cpp)
meshfit_test(fit_patches_test SOURCES fit_patches_test.cpp fit_test_meshes.cpp DEPS TBB::tbb)
meshfit_test(fit_input_test SOURCES fit_input_test.cpp fit_test_meshes.cpp)
