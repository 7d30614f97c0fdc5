#pragma once
//! \file
//! Private: one parser per mesh format over the whole file in memory.
//! Each returns the soup with `format` set (the PLY and STL parsers pick the variant from
//! the content) and `source` set to `source`; `source` names the file in every message.
//! \throw InvalidInputError "<source>:<line>: <problem>" (text) or
//!        "<source>: <problem> at record N (byte offset X)" (binary).

#include <string>
#include <string_view>

#include "meshfit/mesh/polygon_soup.h"

namespace meshfit::detail {

PolygonSoup read_obj(std::string_view data, std::string source);
PolygonSoup read_off(std::string_view data, std::string source);
//! ASCII, binary little-endian or binary big-endian, as the header says.
PolygonSoup read_ply(std::string_view data, std::string source);
//! Binary when the size is exactly 84 + 50 n for the n of the header, else ASCII.
PolygonSoup read_stl(std::string_view data, std::string source);

}  // namespace meshfit::detail
