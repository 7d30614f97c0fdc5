#pragma once
//! \file
//! Write an output file whole or not at all.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string_view>

namespace meshfit {

//! Calls `write` with a stream on a temporary file beside `path`, then renames it to `path`.
//! If `write` throws or the stream fails, the temporary file is removed and `path` is untouched.
//! \throw IoError when the file cannot be created, written or renamed.
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

//! Same for a string that is already complete.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace meshfit
