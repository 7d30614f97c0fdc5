meshfit_test(atomic_file_test SOURCES atomic_file_test.cpp)
meshfit_test(progress_test SOURCES progress_test.cpp)
