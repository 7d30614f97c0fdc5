#pragma once
//! \file
//! Whether a mesh file fits, by the independent checker (support/cad_checker.h), and the
//! classification files that say which corpus files and generated CAD meshes fit.
//!
//! A fit is accepted when `meshfit fit FILE` (default options, plus those the classification
//! names) exits 0 and the written STEP, read back by OpenCASCADE, is valid (BRepCheck), has a
//! solid per closed component of the mesh and free edges exactly when the mesh has a boundary
//! (after re-sewing), and lies within 1 % of the diagonal of every mesh vertex (0.5 % for meshes of
//! 10k faces or more).

#include <filesystem>
#include <string>
#include <vector>

namespace meshfit::test {

struct FitVerdict {
  int exit_code = -1;
  //! Empty when accepted; else what failed: "exit N: <last stderr line>" when the fit failed, or the
  //! checker's criteria not met ("checker: ..."), "; "-separated.
  std::string failure;
  //! Every figure (patches, fallbacks, the checker's summary), for a test's message.
  std::string summary;
  std::size_t mesh_faces = 0;
  double deviation = 0;  //!< the checker's largest mesh -> surface distance over the diagonal
};

//! Fits `mesh_file` into `work` (which must exist) with `extra` options and judges the result.
FitVerdict fit_verdict(const std::filesystem::path& mesh_file, const std::filesystem::path& work, const std::vector<std::string>& extra);

//! One line of a classification file: `name<TAB>status<TAB>reason`.
//! status: fits | refused | known-failure.
//! - fits: the reason says what the file is.
//! - refused / known-failure: the reason is `KEY -- explanation`; KEY is text the refusal (exit 3)
//!   or today's failure (the fit's message, or the checker's failed criteria) contains.
//! A fits or known-failure reason that starts with "with --repair: " is about the fit with
//! --repair; without it the file is refused, the refusal naming --repair.
struct Classification {
  std::string name, status, reason;
  std::size_t line = 0;
  std::string key() const;   //!< the reason (after "with --repair: ") up to " -- "
  bool with_repair() const;  //!< a fits or known-failure line whose reason starts with "with --repair: "
};

//! Reads a classification file; a malformed line is a test failure naming the line.
std::vector<Classification> read_classification(const std::filesystem::path& path);

//! Checks one classified file against its line (gtest expectations): fits → accepted; refused →
//! exit 3 with the key in the message; known-failure → still failing, the key in what fails.
void expect_classification_holds(const Classification& c, const std::filesystem::path& mesh_file);

}  // namespace meshfit::test
