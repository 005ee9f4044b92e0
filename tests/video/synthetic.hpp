// A synthetic animation that looks like a render: a vertical sky gradient over a floor with grid
// lines, a swinging two-link "pendulum" (thick antialiased segments with round ends) and a disc
// and a square that move across the picture. Frame i of any size, computed from i alone.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "image/png.hpp"

namespace cardan::video::test {

// Coverage (0..1) of a pixel centre at distance d from an edge: a one-pixel ramp.
inline double coverage(double d) { return std::clamp(0.5 - d, 0.0, 1.0); }

// Distance from p to the segment a-b.
inline double segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double ux = bx - ax, uy = by - ay, vx = px - ax, vy = py - ay;
  const double t = std::clamp((vx * ux + vy * uy) / (ux * ux + uy * uy), 0.0, 1.0);
  const double dx = vx - t * ux, dy = vy - t * uy;
  return std::sqrt(dx * dx + dy * dy);
}

inline void blend(std::uint8_t* p, double a, int r, int g, int b) {
  if (a <= 0) return;
  p[0] = std::uint8_t(std::lround(p[0] + a * (r - p[0])));
  p[1] = std::uint8_t(std::lround(p[1] + a * (g - p[1])));
  p[2] = std::uint8_t(std::lround(p[2] + a * (b - p[2])));
}

inline image::Rgba8 synthetic_frame(int width, int height, int i, int frames = 60) {
  image::Rgba8 img{width, height, std::vector<std::uint8_t>(std::size_t(width) * height * 4)};
  const double s = std::min(width, height);
  const double phase = 2 * M_PI * i / frames;
  const double ox = 0.5 * width, oy = 0.18 * height;                         // pivot
  const double a1 = 0.6 * std::sin(phase), a2 = a1 + 0.9 * std::sin(2 * phase + 0.5);
  const double x1 = ox + 0.3 * s * std::sin(a1), y1 = oy + 0.3 * s * std::cos(a1);
  const double x2 = x1 + 0.25 * s * std::sin(a2), y2 = y1 + 0.25 * s * std::cos(a2);
  const double cx = width * (0.15 + 0.7 * i / frames), cy = 0.7 * height;   // moving disc
  const double qx = width * (0.85 - 0.6 * i / frames), qy = 0.35 * height;  // moving square
  const double horizon = 0.62 * height;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &img.pixels[(std::size_t(y) * width + x) * 4];
      const double px = x + 0.5, py = y + 0.5;
      if (py < horizon) {                                                    // sky: blue to pale
        const double t = py / horizon;
        p[0] = std::uint8_t(60 + 150 * t), p[1] = std::uint8_t(90 + 130 * t), p[2] = std::uint8_t(160 + 80 * t);
      } else {                                                               // floor: grey, darker far
        const double t = (py - horizon) / (height - horizon);
        const int v = int(110 + 90 * t);
        p[0] = std::uint8_t(v), p[1] = std::uint8_t(v), p[2] = std::uint8_t(v - 10);
        const double depth = 1.0 / (0.05 + t);                               // grid in perspective
        const double gx = (px - ox) / (0.04 * s * (1 + 4 * t)), gz = depth;
        const double lx = std::abs(gx - std::round(gx)) * 0.04 * s * (1 + 4 * t);
        const double lz = std::abs(gz - std::round(gz)) * (0.05 + t) * (0.05 + t) * (height - horizon);
        blend(p, 0.6 * std::max(coverage(lx - 0.5), coverage(lz - 0.5)), 70, 70, 70);
      }
      blend(p, coverage(std::sqrt((px - cx) * (px - cx) + (py - cy) * (py - cy)) - 0.08 * s), 230, 120, 40);
      blend(p, coverage(std::max(std::abs(px - qx), std::abs(py - qy)) - 0.06 * s), 40, 170, 90);
      blend(p, coverage(segment_distance(px, py, ox, oy, x1, y1) - 0.025 * s), 200, 50, 50);
      blend(p, coverage(segment_distance(px, py, x1, y1, x2, y2) - 0.02 * s), 50, 80, 210);
      p[3] = 255;
    }
  }
  return img;
}

}  // namespace cardan::video::test
