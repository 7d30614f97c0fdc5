#pragma once
//! \file
//! The exception hierarchy of meshfit. Every error carries its full message in `what()`;
//! the command-line tool maps each kind to an exit code (see `exit_code`).

#include <stdexcept>
#include <string>

namespace meshfit {

//! Base of all meshfit errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! The input (file, mesh, corner list, edit) cannot be used. Exit code 3.
class InvalidInputError : public Error {
 public:
  using Error::Error;
};

//! A file could not be read or written (missing, directory, permissions, disk). Exit code 3.
class IoError : public Error {
 public:
  using Error::Error;
};

//! A topological condition failed (non-manifold mesh, invalid layout or edit). Exit code 3.
class TopologyError : public Error {
 public:
  using Error::Error;
};

//! A numerical solve failed. Exit code 1.
class SolverError : public Error {
 public:
  using Error::Error;
};

//! An internal invariant failed: a bug in meshfit. Exit code 1.
class InternalError : public Error {
 public:
  using Error::Error;
};

//! Exit code of the command-line tool for an exception: 3 for bad input, 1 otherwise.
int exit_code(const std::exception& e) noexcept;

}  // namespace meshfit
