// Pixel comparison of a render with a stored baseline image, for regression checks across
// machines (`cardan check --baseline-dir`).
//
// llvmpipe's output is bit-identical on one CPU class but moves a few hundred channel values by
// 2 or 3 levels on another (vector width, FMA), so the pixel SHA-256 of a library fails there,
// while a phash tolerance wide enough for that also accepts a 1-pixel shift of the chain or the
// next frame of an animation. Comparing with the baseline image itself separates the two: the
// rasteriser's noise moves few pixels by little, a real change moves edges by much.
//
// The verdict of one output, in order:
//   1. its pixel SHA-256 is an accepted one of its library entry: pass;
//   2. a baseline image is stored: pass when it is of the same size, is itself an accepted baseline
//      (its SHA-256 is listed, so a stale image cannot decide), at most `fraction` of the pixels
//      differ in any channel, and no channel of any pixel differs by more than `channel` levels;
//      fail otherwise;
//   3. no baseline image: the phash rule of compare_hash (library.hpp), near or fail.
// Unlisted and missing files keep their verdicts.
#pragma once

#include <cstdint>
#include <string>

#include "hash/library.hpp"
#include "image/png.hpp"

namespace cardan::hash {

struct PixelTolerance {
  double fraction = 0.01;  // largest share of pixels that may differ at all (0.01 = 1%)
  int channel = 3;         // largest difference of any channel of any pixel, in levels of 0..255
};

// How two images of RGBA8 pixels differ.
struct PixelDiff {
  int width = 0, height = 0;                    // of the new image
  int baseline_width = 0, baseline_height = 0;
  std::uint64_t pixels = 0;                     // pixels compared: width * height, 0 when sizes differ
  std::uint64_t differing = 0;                  // pixels with any channel different
  int max_diff = 0;                             // largest |new - baseline| of any channel of any pixel
  int max_x = -1, max_y = -1;                   // the first pixel (row by row from the top) with it
  int max_channel = -1;                         // its channel: 0..3 for R, G, B, A
  int max_new = 0, max_baseline = 0;            // that channel's values there
  bool same_size() const { return width == baseline_width && height == baseline_height; }
  // differing / pixels (0 when nothing was compared).
  double fraction() const;
};

// Compares `fresh` with `baseline` pixel by pixel (only the sizes when they differ).
PixelDiff diff_pixels(const image::Rgba8& fresh, const image::Rgba8& baseline);

// "97 of 19200 pixels differ (0.505%, tolerance 1%), max channel difference 2 (G at x 31, y 40:
// 118 vs 116; tolerance 3)", for images of the same size.
std::string pixel_summary(const PixelDiff& diff, const PixelTolerance& tolerance);

// Same size, at most tolerance.fraction of the pixels differing and no channel beyond tolerance.channel.
bool within(const PixelDiff& diff, const PixelTolerance& tolerance);

// What decided a verdict.
enum class Basis {
  sha256,          // an accepted pixel SHA-256 (pass)
  pixels,          // the baseline image, within or beyond the pixel tolerance
  size,            // the baseline image has another size (fail)
  stale_baseline,  // the baseline image is not one of the entry's accepted baselines (fail)
  phash,           // no baseline image: the phash distance (near or fail)
  listing,         // unlisted or missing
};

struct OutputCheck {
  Comparison hash;                   // compare_hash's: the phash distance and closest baseline
  Verdict verdict = Verdict::fail;   // the final verdict
  Basis basis = Basis::listing;
  bool baseline_image = false;       // a baseline image was compared
  PixelDiff diff;                    // with baseline_image
  // "pass", "pass (pixels)", "near", "FAIL", "UNLISTED" or "MISSING".
  std::string name() const;
};

// The verdict of one output from compare_hash's `by_hash` for its library `entry`, and, when the
// SHA-256 did not pass, the decoded new image and baseline image (baseline nullptr: none stored;
// both may be nullptr when by_hash is a pass, unlisted or missing: they are not looked at then).
OutputCheck judge_output(const Comparison& by_hash, const LibraryEntry* entry, const image::Rgba8* fresh,
                         const image::Rgba8* baseline, const PixelTolerance& tolerance);

// True when judge_output would look at the images: the SHA-256 failed (verdict near or fail).
bool pixels_can_decide(const Comparison& by_hash);

// The difference of two images, amplified: where the pixels are equal the baseline dimmed to a
// quarter of its luma, where they differ red of 96 + 8 d (d the largest channel difference, full
// red from d = 20), so a 1-level change shows; magenta where only one image covers, grey where
// neither does. Width and height are the larger of the two.
image::Rgba8 difference_image(const image::Rgba8& fresh, const image::Rgba8& baseline);

}  // namespace cardan::hash
