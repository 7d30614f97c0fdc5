meshfit_module(fit
  SOURCES
    continuity.cpp
    control_point_map.cpp
    fit_input.cpp
    linear_solver.cpp
    multilevel_solver.cpp
    parametrize.cpp
    patch_assembly.cpp
    patch_fitter.cpp
    supernodal_cholesky.cpp
    thin_plate.cpp
    fit_patches.cpp
    deviation.cpp
    partial_refit.cpp
    fit_layout.cpp
  DEPS meshfit_spline meshfit_layout TBB::tbb)

# The sparse solvers' backend (linear_solver.h): SuiteSparse's CHOLMOD and UMFPACK when found, else
# Eigen's own. SuiteSparse 7 installs CMake packages; Debian 12's 5.12 does not, so its headers and
# libraries are looked up directly (the libraries with the ones they call, for static builds).
option(MESHFIT_WITH_SUITESPARSE "Solve with SuiteSparse (CHOLMOD, UMFPACK) when it is found" ON)
set(MESHFIT_SPARSE_BACKEND "eigen")
if(MESHFIT_WITH_SUITESPARSE)
  find_package(CHOLMOD CONFIG QUIET)
  find_package(UMFPACK CONFIG QUIET)
  if(TARGET SuiteSparse::CHOLMOD AND TARGET SuiteSparse::UMFPACK)
    target_link_libraries(meshfit_fit PRIVATE SuiteSparse::UMFPACK SuiteSparse::CHOLMOD)
    set(MESHFIT_SPARSE_BACKEND "suitesparse (CMake packages CHOLMOD ${CHOLMOD_VERSION}, UMFPACK ${UMFPACK_VERSION})")
  else()
    find_path(MESHFIT_SUITESPARSE_INCLUDE_DIR NAMES cholmod.h umfpack.h PATH_SUFFIXES suitesparse)
    set(suitesparse_libraries "")
    set(suitesparse_missing "")
    foreach(name umfpack cholmod amd colamd camd ccolamd suitesparseconfig)
      find_library(MESHFIT_SUITESPARSE_${name}_LIBRARY NAMES ${name})
      if(MESHFIT_SUITESPARSE_${name}_LIBRARY)
        list(APPEND suitesparse_libraries ${MESHFIT_SUITESPARSE_${name}_LIBRARY})
      else()
        list(APPEND suitesparse_missing ${name})
      endif()
    endforeach()
    if(MESHFIT_SUITESPARSE_INCLUDE_DIR AND NOT suitesparse_missing)
      find_package(LAPACK QUIET)  # finds BLAS too; CHOLMOD's supernodal kernels call both
      target_include_directories(meshfit_fit PRIVATE ${MESHFIT_SUITESPARSE_INCLUDE_DIR})
      target_link_libraries(meshfit_fit PRIVATE ${suitesparse_libraries} ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})
      set(MESHFIT_SPARSE_BACKEND "suitesparse (${MESHFIT_SUITESPARSE_INCLUDE_DIR})")
    elseif(NOT MESHFIT_SUITESPARSE_INCLUDE_DIR)
      message(STATUS "meshfit: SuiteSparse headers (cholmod.h, umfpack.h) not found")
    else()
      message(STATUS "meshfit: SuiteSparse libraries not found: ${suitesparse_missing}")
    endif()
  endif()
  if(NOT MESHFIT_SPARSE_BACKEND STREQUAL "eigen")
    target_compile_definitions(meshfit_fit PRIVATE MESHFIT_HAVE_SUITESPARSE)
  endif()
endif()
message(STATUS "meshfit: sparse linear solvers: ${MESHFIT_SPARSE_BACKEND}")
