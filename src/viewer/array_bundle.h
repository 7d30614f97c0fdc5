#pragma once
//! \file
//! A JSON document with named binary arrays after it: what the viewer sends when arrays are large
//! (the layout's cut mesh), so that the page reads them as typed arrays without base64 or a parse of
//! numbers. Layout (all integers little-endian):
//!
//!   bytes 0–7    "MFBUNDLE"
//!   bytes 8–11   uint32 n: the length of the JSON text
//!   bytes 12–    the JSON text (UTF-8), padded with spaces to a multiple of 4 bytes
//!   then         the arrays, one after another
//!
//! The JSON's member "arrays" says where each array is: {"NAME": {"type": "float32" | "uint32" |
//! "int32", "offset": bytes from the first byte after the padded text (a multiple of 4), "count":
//! values}}.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace meshfit::view {

//! The HTTP Content-Type of a bundle.
inline constexpr const char* array_bundle_content_type = "application/vnd.meshfit.bundle";

class ArrayBundle {
 public:
  void add_float32(const std::string& name, std::span<const double> values);
  void add_uint32(const std::string& name, std::span<const std::uint32_t> values);
  void add_int32(const std::string& name, std::span<const std::int32_t> values);
  //! The bundle's bytes: `document` with "arrays" added (it must be an object without one).
  std::string bytes(nlohmann::json document) const;

 private:
  struct Array {
    std::string name;
    const char* type;
    std::size_t count;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Array> arrays_;
};

//! A bundle read back: its JSON (with "arrays") and each array's little-endian bytes.
struct ReadBundle {
  nlohmann::json document;
  struct Array {
    std::string type;
    std::size_t count = 0;
    std::string_view bytes;  //!< into the bundle read
  };
  std::map<std::string, Array> arrays;

  //! The values of array `name` (its type must be `type`: "float32", "uint32" or "int32").
  //! \throw InvalidInputError when there is no such array or it has another type.
  std::vector<float> float32(const std::string& name) const;
  std::vector<std::uint32_t> uint32(const std::string& name) const;
  std::vector<std::int32_t> int32(const std::string& name) const;
};

//! Reads a bundle; the arrays point into `bytes`, which must outlive the result.
//! \throw InvalidInputError for bytes that are not a well-formed bundle (wrong magic, a JSON text
//!        past the end or not an object, an array past the end, unaligned or of an unknown type).
ReadBundle read_array_bundle(std::string_view bytes);

}  // namespace meshfit::view
