#pragma once
//! \file
//! 64-bit FNV-1a over little-endian integers, and a hash as 16 lowercase hex digits: the ids the
//! viewer and the reports give meshes and tilings, the same on every platform.

#include <cstdint>
#include <string>

namespace meshfit {

class Fnv1a {
 public:
  //! Adds the low `n_bytes` bytes of `value`, least significant first.
  void add(std::uint64_t value, int n_bytes) {
    for (int i = 0; i < n_bytes; ++i) {
      h_ ^= (value >> (8 * i)) & 0xffu;
      h_ *= 0x100000001b3ull;
    }
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

//! `v` as 16 lowercase hex digits.
inline std::string hex16(std::uint64_t v) {
  static constexpr char digits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 0; i < 16; ++i) s[static_cast<std::size_t>(15 - i)] = digits[(v >> (4 * i)) & 0xfu];
  return s;
}

}  // namespace meshfit
