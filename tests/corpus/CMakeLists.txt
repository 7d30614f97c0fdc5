# The whole dev corpus and the generated CAD meshes, each classified (fits / refused /
# known-failure) in a data file beside these tests and checked against its line.
add_library(meshfit_fit_verdict STATIC fit_verdict.cpp)
target_link_libraries(meshfit_fit_verdict PUBLIC meshfit_cad_checker meshfit_test_support PRIVATE meshfit meshfit_options)

# The corpus tests are one a line of the data file: a changed file rebuilds (and so rediscovers) them.
set_source_files_properties(corpus_classification_test.cpp PROPERTIES OBJECT_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus-classification.tsv)
meshfit_test(corpus_classification_test SOURCES corpus_classification_test.cpp DEPS meshfit_fit_verdict LABELS corpus)
target_compile_definitions(corpus_classification_test PRIVATE
  MESHFIT_CORPUS_CLASSIFICATION="${CMAKE_CURRENT_SOURCE_DIR}/corpus-classification.tsv")
meshfit_test(cad_meshes_test SOURCES cad_meshes_test.cpp DEPS meshfit_fit_verdict meshfit_cad_meshes LABELS cad)
target_compile_definitions(cad_meshes_test PRIVATE
  MESHFIT_CAD_MESH_CLASSIFICATION="${CMAKE_CURRENT_SOURCE_DIR}/cad-mesh-classification.tsv")

# write-cad-meshes FOLDER: the generated meshes as STL files (scripts/corpus-report, benchmarks).
add_executable(write-cad-meshes write_cad_meshes.cpp)
target_link_libraries(write-cad-meshes PRIVATE meshfit_cad_meshes meshfit_options)

# check-cad MESH CAD_FILE: the independent check of a written CAD file as JSON (scripts/corpus-report).
add_executable(check-cad check_cad.cpp)
target_link_libraries(check-cad PRIVATE meshfit_cad_checker meshfit_options)
