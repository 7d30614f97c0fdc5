#include "meshfit/core/json_file.h"

#include <string>

#include "meshfit/core/error.h"
#include "meshfit/core/text_file.h"

namespace meshfit {

nlohmann::json parse_json_text(std::string_view text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InvalidInputError(source + ": not valid JSON (" + e.what() + ")");
  } catch (const nlohmann::json::out_of_range& e) {
    // The parser's only out_of_range: a number that overflows a double.
    throw InvalidInputError(source + ": not valid JSON (" + e.what() + "; numbers must be finite doubles)");
  }
}

std::string json_quoted(std::string_view text) {
  return nlohmann::json(std::string(text)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

nlohmann::json read_json_file(const std::filesystem::path& path, const char* kind) {
  return parse_json_text(read_text_file(path, std::string("a ") + kind), path.string());
}

}  // namespace meshfit
