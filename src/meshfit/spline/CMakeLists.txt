meshfit_module(spline
  SOURCES
    knot_vector.cpp
    basis.cpp
    bspline_curve.cpp
    bspline_surface.cpp
    uniform_basis.cpp
  DEPS meshfit_core)
