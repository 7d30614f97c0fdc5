#include "viewer/array_bundle.h"

#include <algorithm>
#include <cstring>

#include "meshfit/core/error.h"
#include "meshfit/core/json_file.h"
#include "viewer/base64.h"

namespace meshfit::view {
namespace {

constexpr std::string_view magic = "MFBUNDLE";

void append_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::uint32_t read_u32(std::string_view bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t{static_cast<std::uint8_t>(bytes[at + static_cast<std::size_t>(i)])} << (8 * i);
  return v;
}

template <class T>
std::vector<T> values_of(const ReadBundle& b, const std::string& name, const char* type) {
  const auto it = b.arrays.find(name);
  if (it == b.arrays.end()) throw InvalidInputError("bundle: no array \"" + name + "\"");
  if (it->second.type != type) throw InvalidInputError("bundle: array \"" + name + "\" is " + it->second.type + ", not " + type);
  std::vector<T> out(it->second.count);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::uint32_t bits = read_u32(it->second.bytes, 4 * i);
    std::memcpy(&out[i], &bits, 4);
  }
  return out;
}

}  // namespace

void ArrayBundle::add_float32(const std::string& name, std::span<const double> values) {
  arrays_.push_back({name, "float32", values.size(), float32_bytes(values)});
}
void ArrayBundle::add_uint32(const std::string& name, std::span<const std::uint32_t> values) {
  arrays_.push_back({name, "uint32", values.size(), uint32_bytes(values)});
}
void ArrayBundle::add_int32(const std::string& name, std::span<const std::int32_t> values) {
  arrays_.push_back({name, "int32", values.size(), int32_bytes(values)});
}

std::string ArrayBundle::bytes(nlohmann::json document) const {
  nlohmann::json arrays = nlohmann::json::object();
  std::size_t offset = 0;
  for (const Array& a : arrays_) {
    arrays[a.name] = {{"type", a.type}, {"offset", offset}, {"count", a.count}};
    offset += a.bytes.size();  // a multiple of 4
  }
  document["arrays"] = std::move(arrays);
  std::string text = document.dump();
  const std::size_t n = text.size();
  text.resize((n + 3) / 4 * 4, ' ');

  std::string out;
  out.reserve(magic.size() + 4 + text.size() + offset);
  out.append(magic);
  append_u32(out, static_cast<std::uint32_t>(n));
  out.append(text);
  for (const Array& a : arrays_) out.append(reinterpret_cast<const char*>(a.bytes.data()), a.bytes.size());
  return out;
}

std::vector<float> ReadBundle::float32(const std::string& name) const { return values_of<float>(*this, name, "float32"); }
std::vector<std::uint32_t> ReadBundle::uint32(const std::string& name) const { return values_of<std::uint32_t>(*this, name, "uint32"); }
std::vector<std::int32_t> ReadBundle::int32(const std::string& name) const { return values_of<std::int32_t>(*this, name, "int32"); }

ReadBundle read_array_bundle(std::string_view bytes) {
  if (bytes.size() < magic.size() + 4 || bytes.substr(0, magic.size()) != magic)
    throw InvalidInputError("bundle: does not start with \"MFBUNDLE\" and a length");
  const std::size_t n = read_u32(bytes, magic.size());
  const std::size_t text_at = magic.size() + 4;
  if (n > bytes.size() - text_at) throw InvalidInputError("bundle: its JSON text (" + std::to_string(n) + " bytes) runs past the end");
  const std::size_t arrays_at = std::min(bytes.size(), text_at + (n + 3) / 4 * 4);
  ReadBundle b;
  b.document = parse_json_text(bytes.substr(text_at, n), "bundle");
  if (!b.document.is_object() || !b.document.contains("arrays") || !b.document["arrays"].is_object())
    throw InvalidInputError("bundle: its JSON is not an object with \"arrays\"");
  for (const auto& item : b.document["arrays"].items()) {
    // Named variables, not a structured binding: clang 14 cannot capture one in a lambda.
    const std::string name = item.key();
    const nlohmann::json& a = item.value();
    const auto field = [&](const char* key) -> std::size_t {
      if (!a.is_object() || !a.contains(key) || !a[key].is_number_unsigned()) throw InvalidInputError("bundle: array \"" + name + "\" has no " + key);
      return a[key].get<std::size_t>();
    };
    if (!a.is_object() || !a.contains("type") || !a["type"].is_string()) throw InvalidInputError("bundle: array \"" + name + "\" has no type");
    const std::string type = a["type"].get<std::string>();
    if (type != "float32" && type != "uint32" && type != "int32") throw InvalidInputError("bundle: array \"" + name + "\" has type \"" + type + "\"");
    const std::size_t offset = field("offset"), count = field("count");
    const std::size_t room = bytes.size() - arrays_at;
    if (offset % 4 != 0 || offset > room || count > (room - offset) / 4)
      throw InvalidInputError("bundle: array \"" + name + "\" (" + std::to_string(count) + " values at offset " + std::to_string(offset) +
                              ") is unaligned or not inside the " + std::to_string(room) + " bytes of arrays");
    b.arrays[name] = {type, count, bytes.substr(arrays_at + offset, 4 * count)};
  }
  return b;
}

}  // namespace meshfit::view
