// The colours of the pictures (render.h): a light background, grey hillshade, dark wireframe, brown
// contours, and the colour ramps as piecewise-linear interpolation between stops.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace tinopt {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0..1
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

inline constexpr Rgb kBackground{1, 1, 1};
inline constexpr Rgb kWireColour{0.11, 0.11, 0.13};
inline constexpr Rgb kContourColour{0.55, 0.32, 0.08};
inline constexpr Rgb kHighlightColour{0.84, 0.15, 0.16};
inline constexpr Rgb kOutlineColour{0.45, 0.45, 0.45};
inline constexpr Rgb kBreaklineColour{0.0, 0.42, 0.85};  // constraints on maps: blue lines,
inline constexpr Rgb kBoundaryColour{0.5, 0.1, 0.62};     // a purple boundary (red is the highlight's)
inline constexpr Rgb kTextColour{0.13, 0.13, 0.13};

// Value of t in [0, 1] (clamped; NaN as 0) on a ramp of equally spaced stops.
template <std::size_t N>
Rgb ramp(const std::array<Rgb, N>& stops, double t) {
  if (!(t > 0)) return stops.front();
  if (t >= 1) return stops.back();
  const double f = t * static_cast<double>(N - 1);
  const std::size_t k = std::min(static_cast<std::size_t>(f), N - 2);
  const double u = f - static_cast<double>(k);
  const Rgb &a = stops[k], &b = stops[k + 1];
  return {a.r + u * (b.r - a.r), a.g + u * (b.g - a.g), a.b + u * (b.b - a.b)};
}

inline Rgb hex(std::uint32_t rgb) {
  return {((rgb >> 16) & 255) / 255.0, ((rgb >> 8) & 255) / 255.0, (rgb & 255) / 255.0};
}

// Hypsometric tint, low to high: green lowland, yellow and tan hills, brown, pale summits.
inline Rgb elevation_colour(double t) {
  static const std::array<Rgb, 6> stops{hex(0x6aa56e), hex(0xb5cf86), hex(0xede3a0), hex(0xd9b27c),
                                        hex(0xa9825e), hex(0xeeeae4)};
  return ramp(stops, t);
}

// Difference map, none to most: ColorBrewer YlOrRd (sequential, legible in grey print).
inline Rgb difference_colour(double t) {
  static const std::array<Rgb, 9> stops{hex(0xffffcc), hex(0xffeda0), hex(0xfed976), hex(0xfeb24c), hex(0xfd8d3c),
                                        hex(0xfc4e2a), hex(0xe31a1c), hex(0xbd0026), hex(0x800026)};
  return ramp(stops, t);
}

// 8-bit channel of a 0..1 value, rounded.
inline std::uint32_t to_byte(double v) { return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); }

// Opaque pixel in cairo's native 32-bit xRGB / premultiplied ARGB layout.
inline std::uint32_t to_pixel(const Rgb& c) {
  return 0xff000000u | (to_byte(c.r) << 16) | (to_byte(c.g) << 8) | to_byte(c.b);
}

}  // namespace tinopt
