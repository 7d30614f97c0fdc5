meshfit_module(fit
  SOURCES
    fit_input.cpp
    multilevel_solver.cpp
    parametrize.cpp
    patch_fitter.cpp
    supernodal_cholesky.cpp
    fit_patches.cpp
    deviation.cpp
    partial_refit.cpp
    fit_layout.cpp
  DEPS meshfit_spline meshfit_layout TBB::tbb)
