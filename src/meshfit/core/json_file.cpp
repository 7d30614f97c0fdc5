#include "meshfit/core/json_file.h"

#include <fstream>
#include <sstream>
#include <string>

#include "meshfit/core/error.h"

namespace meshfit {

nlohmann::json read_json_file(const std::filesystem::path& path, const char* kind) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) throw IoError(name + ": no such file");
  if (status.type() == std::filesystem::file_type::directory) throw IoError(name + ": is a directory, not a " + kind);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(name + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(name + ": read failed");
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InvalidInputError(name + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace meshfit
