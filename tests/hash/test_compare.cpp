// Pixel comparison with a baseline image: what passes (identical, +-2 levels on 0.5% of the
// pixels), what fails (a 1-pixel shift of a rendered chain, the next frame of an animation, one
// pixel off by 4 levels, too many pixels off by 1, another size, a stale baseline image), the
// numbers measured, the order of the verdict rules, and the amplified difference image.
//
// tests/hash/renders/ holds two frames of scenes/double.toml, 1/30 s apart:
//   cardan render scenes/double.toml --set simulation.t_end=2 --set 'output[0].width=160'
//     --set 'output[0].height=120' --set 'output[0].fps=30' --set 'output[0].t_start=1.0'
//     --set 'output[0].t_end=1.04'
// (frame_000000.png is double_160x120_t1.000.png, frame_000001.png double_160x120_t1.033.png).
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "hash/compare.hpp"
#include "hash/hash_file.hpp"
#include "hash/imagehash.hpp"
#include "io/sha256.hpp"
#include "image/png.hpp"

using namespace cardan;
using namespace cardan::hash;

namespace {

const std::filesystem::path kRenders = std::filesystem::path(CARDAN_SOURCE_DIR) / "tests/hash/renders";

image::Rgba8 chain() { return image::read_png(kRenders / "double_160x120_t1.000.png"); }

std::string sha(const image::Rgba8& im) { return io::sha256_hex(im.pixels.data(), im.pixels.size()); }

// A library entry accepting `im`, and compare_hash's result for a new image whose sha256 differs.
struct Setup {
  LibraryEntry entry;
  Comparison by_hash;
};
Setup accepting(const image::Rgba8& im) {
  Setup s;
  s.entry.file = "f.png";
  s.entry.accepted.push_back({sha(im), std::string(64, '0'), "machine A"});
  s.by_hash.file = "f.png";
  s.by_hash.verdict = Verdict::near;
  s.by_hash.distance = 1;
  return s;
}

// `im` shifted right by one pixel, the first column repeated.
image::Rgba8 shifted_right(const image::Rgba8& im) {
  image::Rgba8 out = im;
  for (int y = 0; y < im.height; ++y)
    for (int x = 1; x < im.width; ++x)
      for (int c = 0; c < 4; ++c)
        out.pixels[(std::size_t(y) * im.width + x) * 4 + c] = im.pixels[(std::size_t(y) * im.width + x - 1) * 4 + c];
  return out;
}

std::uint8_t& at(image::Rgba8& im, int x, int y, int c) { return im.pixels[(std::size_t(y) * im.width + x) * 4 + c]; }

}  // namespace

TEST_CASE("compare: identical images pass with nothing differing") {
  const image::Rgba8 a = chain();
  REQUIRE(a.width == 160);
  REQUIRE(a.height == 120);
  const PixelDiff d = diff_pixels(a, a);
  CHECK(d.same_size());
  CHECK(d.pixels == 19200);
  CHECK(d.differing == 0);
  CHECK(d.fraction() == 0.0);
  CHECK(d.max_diff == 0);
  CHECK(d.max_channel == -1);
  CHECK(within(d, {}));
  CHECK(within(d, {0.0, 0}));
  const Setup s = accepting(a);
  const OutputCheck k = judge_output(s.by_hash, &s.entry, &a, &a, {});
  CHECK(k.verdict == Verdict::pass);
  CHECK(k.basis == Basis::pixels);
  CHECK(k.name() == "pass (pixels)");
}

TEST_CASE("compare: +-2 levels on 0.5% of the pixels passes, with the fraction and maximum measured") {
  const image::Rgba8 base = chain();
  image::Rgba8 fresh = base;
  // Every 200th pixel (96 of 19200 = 0.5%): one channel, cycling R, G, B, moved 2 levels towards the
  // middle (so nothing clips), the sign alternating where the value allows.
  int changed = 0, first_x = -1, first_y = -1, first_c = -1;
  for (int p = 0; p < 19200; p += 200, ++changed) {
    const int x = p % 160, y = p / 160, c = changed % 3;
    std::uint8_t& v = at(fresh, x, y, c);
    v = std::uint8_t(v >= 128 ? v - 2 : v + 2);
    if (first_x < 0) first_x = x, first_y = y, first_c = c;
  }
  REQUIRE(changed == 96);
  const PixelDiff d = diff_pixels(fresh, base);
  CHECK(d.differing == 96);
  CHECK(d.fraction() == Approx(0.005).epsilon(1e-12));
  CHECK(d.max_diff == 2);
  // The first pixel with the largest difference is the first one changed.
  CHECK(d.max_x == first_x);
  CHECK(d.max_y == first_y);
  CHECK(d.max_channel == first_c);
  CHECK(std::abs(d.max_new - d.max_baseline) == 2);
  CHECK(within(d, {}));
  CHECK_FALSE(within(d, {0.01, 1}));    // the channel limit is what admits it
  CHECK_FALSE(within(d, {0.004, 3}));   // and the fraction limit
  const Setup s = accepting(base);
  CHECK(judge_output(s.by_hash, &s.entry, &fresh, &base, {}).verdict == Verdict::pass);
  CHECK(pixel_summary(d, {}) == "96 of 19200 pixels differ (0.5%, tolerance 1%), max channel difference 2 (R at x 0, y 0: " +
                                    std::to_string(d.max_new) + " vs " + std::to_string(d.max_baseline) + "; tolerance 3)");
}

TEST_CASE("compare: a 1-pixel shift of a rendered chain and the next frame fail (the next frame has the same phash)") {
  const image::Rgba8 base = chain();
  const image::Rgba8 moved = shifted_right(base);
  const image::Rgba8 next = image::read_png(kRenders / "double_160x120_t1.033.png");
  const std::string phash_base = hash_rgba8(base, 16).phash;
  const Setup s = accepting(base);
  for (const image::Rgba8* fresh : {&moved, &next}) {
    const PixelDiff d = diff_pixels(*fresh, base);
    INFO(pixel_summary(d, {}));
    CHECK(d.max_diff > 50);              // edges of the links move by far more than llvmpipe's noise
    CHECK_FALSE(within(d, {}));
    CHECK_FALSE(within(d, {0.5, 3}));    // fails on the channel tolerance even with any fraction allowed
    const OutputCheck k = judge_output(s.by_hash, &s.entry, fresh, &base, {});
    CHECK(k.verdict == Verdict::fail);
    CHECK(k.basis == Basis::pixels);
  }
  CHECK(diff_pixels(next, base).fraction() > 0.01);
  // What makes the pixel mode necessary: the next frame has the very same 256-bit phash.
  CHECK(hamming_distance(hash_rgba8(next, 16).phash, phash_base) == 0);
}

TEST_CASE("compare: one pixel 4 levels off fails on the channel tolerance") {
  const image::Rgba8 base = chain();
  image::Rgba8 fresh = base;
  std::uint8_t& v = at(fresh, 70, 50, 1);
  const int before = v;
  v = std::uint8_t(before >= 128 ? before - 4 : before + 4);
  const PixelDiff d = diff_pixels(fresh, base);
  CHECK(d.differing == 1);
  CHECK(d.fraction() == Approx(1.0 / 19200));
  CHECK(d.max_diff == 4);
  CHECK(d.max_x == 70);
  CHECK(d.max_y == 50);
  CHECK(d.max_channel == 1);
  CHECK(d.max_baseline == before);
  CHECK_FALSE(within(d, {}));
  CHECK(within(d, {0.01, 4}));
  const Setup s = accepting(base);
  CHECK(judge_output(s.by_hash, &s.entry, &fresh, &base, {}).verdict == Verdict::fail);
}

TEST_CASE("compare: many pixels 1 level off fail on the fraction; the limits are inclusive") {
  image::Rgba8 base{100, 100, std::vector<std::uint8_t>(100 * 100 * 4, 100)};
  image::Rgba8 fresh = base;
  for (int i = 0; i < 100; ++i) fresh.pixels[std::size_t(i) * 4 * 7] += 1;  // 100 pixels = exactly 1%
  PixelDiff d = diff_pixels(fresh, base);
  CHECK(d.differing == 100);
  CHECK(within(d, {0.01, 1}));
  CHECK_FALSE(within(d, {0.0099, 1}));
  CHECK_FALSE(within(d, {0.01, 0}));
  fresh.pixels[7] += 1;                                                       // alpha counts too: 101 pixels
  d = diff_pixels(fresh, base);
  CHECK(d.differing == 101);
  CHECK_FALSE(within(d, {0.01, 1}));
}

TEST_CASE("compare: another size, a stale baseline image and the order of the rules") {
  const image::Rgba8 base = chain();
  image::Rgba8 wide{161, 120, std::vector<std::uint8_t>(161 * 120 * 4, 255)};
  Setup s = accepting(base);
  PixelDiff d = diff_pixels(wide, base);
  CHECK_FALSE(d.same_size());
  CHECK(d.pixels == 0);
  CHECK_FALSE(within(d, {1.0, 255}));
  OutputCheck k = judge_output(s.by_hash, &s.entry, &wide, &base, {1.0, 255});
  CHECK(k.verdict == Verdict::fail);
  CHECK(k.basis == Basis::size);
  CHECK(k.diff.width == 161);
  CHECK(k.diff.baseline_width == 160);

  // A baseline image the library does not accept cannot decide, even when identical.
  Setup other = accepting(wide);
  k = judge_output(other.by_hash, &other.entry, &base, &base, {});
  CHECK(k.verdict == Verdict::fail);
  CHECK(k.basis == Basis::stale_baseline);

  // An accepted sha256 passes without looking at images; without a baseline image phash decides.
  Comparison sha_pass = s.by_hash;
  sha_pass.verdict = Verdict::pass;
  k = judge_output(sha_pass, &s.entry, nullptr, nullptr, {});
  CHECK(k.verdict == Verdict::pass);
  CHECK(k.basis == Basis::sha256);
  CHECK(k.name() == "pass");
  k = judge_output(s.by_hash, &s.entry, &base, nullptr, {});
  CHECK(k.verdict == Verdict::near);
  CHECK(k.basis == Basis::phash);
  CHECK_FALSE(k.baseline_image);
  // A near phash does not rescue an image beyond the pixel tolerance.
  const image::Rgba8 moved = shifted_right(base);
  CHECK(judge_output(s.by_hash, &s.entry, &moved, &base, {}).verdict == Verdict::fail);
  Comparison unlisted{"f.png", Verdict::unlisted, -1, 0};
  CHECK(judge_output(unlisted, nullptr, &base, &base, {}).verdict == Verdict::unlisted);
  CHECK(pixels_can_decide(s.by_hash));
  CHECK_FALSE(pixels_can_decide(sha_pass));
  CHECK_FALSE(pixels_can_decide(unlisted));
}

TEST_CASE("compare: the difference image shows a 1-level change and marks uncovered parts") {
  image::Rgba8 base{3, 1, {10, 20, 30, 255, 200, 200, 200, 255, 50, 50, 50, 255}};
  image::Rgba8 fresh{2, 2, {10, 20, 30, 255, 200, 201, 200, 255, 0, 0, 0, 255, 0, 0, 0, 255}};
  const image::Rgba8 d = difference_image(fresh, base);
  REQUIRE(d.width == 3);
  REQUIRE(d.height == 2);
  const auto px = [&](int x, int y) {
    const std::uint8_t* p = &d.pixels[(std::size_t(y) * 3 + x) * 4];
    return std::vector<int>{p[0], p[1], p[2], p[3]};
  };
  CHECK(px(0, 0) == std::vector<int>{4, 4, 4, 255});      // equal: luma 18 / 4
  CHECK(px(1, 0) == std::vector<int>{104, 0, 0, 255});    // 1 level: 96 + 8
  CHECK(px(2, 0) == std::vector<int>{255, 0, 255, 255});  // baseline only
  CHECK(px(0, 1) == std::vector<int>{255, 0, 255, 255});  // new only
  CHECK(px(2, 1) == std::vector<int>{128, 128, 128, 255}); // neither
}
