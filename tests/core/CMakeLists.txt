meshfit_test(atomic_file_test SOURCES atomic_file_test.cpp)
meshfit_test(progress_test SOURCES progress_test.cpp)
meshfit_test(allocator_test SOURCES allocator_test.cpp)
meshfit_test(huge_pages_test SOURCES huge_pages_test.cpp DEPS meshfit_huge_pages)
