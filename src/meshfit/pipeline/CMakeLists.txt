meshfit_module(pipeline
  SOURCES fit_job.cpp
  DEPS meshfit_export meshfit_fit meshfit_layout meshfit_mesh nlohmann_json::nlohmann_json TBB::tbb)
