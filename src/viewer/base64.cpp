#include "viewer/base64.h"

#include <cstring>

#include "meshfit/core/error.h"

namespace meshfit::view {
namespace {

constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

int digit_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

//! Appends the 4 little-endian bytes of a 32-bit value.
template <class T>
void append_le(std::vector<std::uint8_t>& out, T value) {
  static_assert(sizeof(T) == 4);
  std::uint32_t bits;
  std::memcpy(&bits, &value, 4);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
}

template <class T, class In>
std::vector<std::uint8_t> bytes_as(std::span<const In> values) {
  std::vector<std::uint8_t> bytes;
  bytes.reserve(4 * values.size());
  for (const In v : values) append_le(bytes, static_cast<T>(v));
  return bytes;
}

}  // namespace

std::string base64_encode(std::span<const std::uint8_t> bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    for (int s = 18; s >= 0; s -= 6) out.push_back(alphabet[(n >> s) & 63]);
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    std::uint32_t n = std::uint32_t{bytes[i]} << 16;
    if (rest == 2) n |= std::uint32_t{bytes[i + 1]} << 8;
    out.push_back(alphabet[(n >> 18) & 63]);
    out.push_back(alphabet[(n >> 12) & 63]);
    out.push_back(rest == 2 ? alphabet[(n >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

std::vector<std::uint8_t> base64_decode(std::string_view text) {
  if (text.size() % 4 != 0) throw InvalidInputError("base64: length " + std::to_string(text.size()) + " is not a multiple of 4");
  std::vector<std::uint8_t> out;
  out.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    const bool last = i + 4 == text.size();
    const int pad = last ? (text[i + 3] == '=') + (text[i + 2] == '=') : 0;
    std::uint32_t n = 0;
    for (int k = 0; k < 4; ++k) {
      const int d = k >= 4 - pad ? 0 : digit_value(text[i + static_cast<std::size_t>(k)]);
      if (d < 0) throw InvalidInputError("base64: bad character at " + std::to_string(i + static_cast<std::size_t>(k)));
      n = (n << 6) | static_cast<std::uint32_t>(d);
    }
    out.push_back(static_cast<std::uint8_t>(n >> 16));
    if (pad < 2) out.push_back(static_cast<std::uint8_t>(n >> 8));
    if (pad < 1) out.push_back(static_cast<std::uint8_t>(n));
  }
  return out;
}

std::vector<std::uint8_t> float32_bytes(std::span<const double> values) { return bytes_as<float>(values); }
std::vector<std::uint8_t> uint32_bytes(std::span<const std::uint32_t> values) { return bytes_as<std::uint32_t>(values); }
std::vector<std::uint8_t> int32_bytes(std::span<const std::int32_t> values) { return bytes_as<std::int32_t>(values); }

std::string base64_float32(std::span<const double> values) { return base64_encode(float32_bytes(values)); }
std::string base64_uint32(std::span<const std::uint32_t> values) { return base64_encode(uint32_bytes(values)); }
std::string base64_int32(std::span<const std::int32_t> values) { return base64_encode(int32_bytes(values)); }

}  // namespace meshfit::view
