#include "meshfit/core/palette.h"

#include <cmath>

namespace meshfit {

Rgb8 hsv_color(double h, double s, double v) {
  const double c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  auto byte = [&](double t) { return static_cast<std::uint8_t>(std::lround(255.0 * (t + m))); };
  return {byte(r), byte(g), byte(b)};
}

double golden_hue(std::size_t id) { return std::fmod(static_cast<double>(id) * 0.6180339887498949, 1.0) * 6.0; }

Rgb8 tile_color(std::size_t tile) { return hsv_color(golden_hue(tile), tile % 2 ? 0.55 : 0.8, tile % 3 == 1 ? 0.8 : 0.95); }

Rgb8 patch_color(std::size_t patch, bool triangle) {
  if (triangle) return hsv_color(golden_hue(patch), patch % 2 ? 0.22 : 0.32, 1.0);
  return hsv_color(golden_hue(patch), patch % 2 ? 0.75 : 0.9, patch % 3 == 1 ? 0.65 : 0.8);
}

}  // namespace meshfit
