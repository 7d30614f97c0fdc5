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

//! Calls `write` with the path of a temporary file beside `path` (not yet created) for a writer
//! that opens files by name, then renames it to `path`. If `write` throws, the temporary file is
//! removed (if it was made) and `path` is untouched.
//! \throw IoError when the file cannot be renamed; whatever `write` throws.
void write_path_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write);

//! Same for a string that is already complete.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace meshfit
