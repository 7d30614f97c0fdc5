#pragma once
//! \file
//! Reading a JSON document from a file, with clear errors.

#include <filesystem>

#include <nlohmann/json.hpp>

namespace meshfit {

//! Parses the file at `path`; `kind` names what it should be in messages ("layout file").
//! \throw IoError when the file is missing, a directory or unreadable; InvalidInputError when it is
//!        not valid JSON (with the parser's position).
nlohmann::json read_json_file(const std::filesystem::path& path, const char* kind);

}  // namespace meshfit
