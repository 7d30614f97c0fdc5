#include "meshfit/core/text_file.h"

#include <fstream>
#include <sstream>

#include "meshfit/core/error.h"

namespace meshfit {

std::string read_text_file(const std::filesystem::path& path, std::string_view kind) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) throw IoError(name + ": no such file");
  if (status.type() == std::filesystem::file_type::directory) throw IoError(name + ": is a directory, not " + std::string(kind));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(name + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(name + ": read failed");
  return text.str();
}

}  // namespace meshfit
