#include "meshfit/core/json_file.h"

#include <string>

#include "meshfit/core/error.h"
#include "meshfit/core/text_file.h"

namespace meshfit {

nlohmann::json read_json_file(const std::filesystem::path& path, const char* kind) {
  const std::string text = read_text_file(path, std::string("a ") + kind);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InvalidInputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace meshfit
