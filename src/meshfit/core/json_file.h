#pragma once
//! \file
//! Reading a JSON document from a file, with clear errors.

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace meshfit {

//! Parses JSON text; `source` names it in messages (a file name).
//! \throw InvalidInputError "<source>: not valid JSON (<the parser's reason and position>)" for text
//!        that is not JSON or holds a number beyond a double's range ("1e999").
nlohmann::json parse_json_text(std::string_view text, const std::string& source);

//! A string from a JSON document as a JSON string literal, quotes included, for messages: control
//! characters (a NUL would cut the message short where it is read as a C string) are escaped and
//! bytes that are not UTF-8 replaced by U+FFFD.
std::string json_quoted(std::string_view text);

//! Parses the file at `path`; `kind` names what it should be in messages ("layout file").
//! \throw IoError when the file is missing, a directory or unreadable; InvalidInputError when it is
//!        not valid JSON (with the parser's position).
nlohmann::json read_json_file(const std::filesystem::path& path, const char* kind);

}  // namespace meshfit
