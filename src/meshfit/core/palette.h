#pragma once
//! \file
//! Colours for ids (tiles, patches), shared by every output that paints them: the PLY files of
//! `meshfit segment` and the browser page of `meshfit view`, so both show the same colours.

#include <array>
#include <cstddef>
#include <cstdint>

namespace meshfit {

using Rgb8 = std::array<std::uint8_t, 3>;

//! HSV (h in [0, 6), s, v in [0, 1]) to 8-bit RGB.
Rgb8 hsv_color(double h, double s, double v);

//! Hue in [0, 6) spaced by the golden angle, so neighbouring ids look different.
double golden_hue(std::size_t id);

//! A colour per tile.
Rgb8 tile_color(std::size_t tile);

//! A colour per patch: quads saturated and a little dark, triangles pastel (low saturation, full
//! brightness), so the two kinds stay apart whatever the hue.
Rgb8 patch_color(std::size_t patch, bool triangle);

}  // namespace meshfit
