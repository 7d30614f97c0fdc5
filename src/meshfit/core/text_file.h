#pragma once
//! \file
//! Reading a small text document (a layout, an edit script) whole.

#include <filesystem>
#include <string>
#include <string_view>

namespace meshfit {

//! The file's bytes. `kind` names what the file should be, for messages ("a layout file").
//! \throw IoError "<path>: no such file" / "is a directory, not <kind>" / "cannot open" / "read failed".
std::string read_text_file(const std::filesystem::path& path, std::string_view kind);

}  // namespace meshfit
