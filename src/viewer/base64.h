#pragma once
//! \file
//! Base64 (RFC 4648, with padding) for the binary arrays of the viewer's JSON: a browser decodes
//! it into a typed array (Float32Array, Uint32Array, Int32Array) in one step.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace meshfit::view {

std::string base64_encode(std::span<const std::uint8_t> bytes);
//! \throw InvalidInputError for text that is not base64 with padding.
std::vector<std::uint8_t> base64_decode(std::string_view text);

//! The values as little-endian float32 / uint32 / int32 bytes.
std::vector<std::uint8_t> float32_bytes(std::span<const double> values);
std::vector<std::uint8_t> uint32_bytes(std::span<const std::uint32_t> values);
std::vector<std::uint8_t> int32_bytes(std::span<const std::int32_t> values);

//! The values as little-endian float32 / uint32 / int32, base64-encoded.
std::string base64_float32(std::span<const double> values);
std::string base64_uint32(std::span<const std::uint32_t> values);
std::string base64_int32(std::span<const std::int32_t> values);

}  // namespace meshfit::view
