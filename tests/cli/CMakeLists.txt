meshfit_test(info_command_test SOURCES info_command_test.cpp)
meshfit_test(fit_command_test SOURCES fit_command_test.cpp)
meshfit_test(fit_defaults_corpus_test SOURCES fit_defaults_corpus_test.cpp DEPS meshfit_cad_checker LABELS corpus)
meshfit_test(fit_corpus_check_test SOURCES fit_corpus_check_test.cpp DEPS meshfit_cad_checker LABELS corpus)
meshfit_test(fit_determinism_corpus_test SOURCES fit_determinism_corpus_test.cpp LABELS corpus)
meshfit_test(command_robustness_test SOURCES command_robustness_test.cpp)
# Renders with Debian's chromium (scripts/setup installs it) and decodes the PNGs with libpng.
find_package(PNG REQUIRED)
meshfit_test(render_command_test SOURCES render_command_test.cpp DEPS PNG::PNG LABELS browser)
