// The HTML report of a check: base64 against RFC 4648's test vectors, which outputs carry images
// (the worst first, capped), and the page itself: verdicts, counts, escaped names, images that
// decode back to the bytes given, nothing external.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "hash/report.hpp"

using namespace cardan::hash;

namespace {

// Decodes standard base64 (the test's own decoder, written from RFC 4648 section 4).
std::string unbase64(const std::string& s) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned buffer = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    const auto v = digits.find(c);
    REQUIRE(v != std::string::npos);
    buffer = buffer << 6 | unsigned(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += char((buffer >> bits) & 0xff);
    }
  }
  return out;
}

OutputCheck make(const std::string& file, Verdict v, Basis b) {
  OutputCheck c;
  c.hash.file = file;
  c.hash.verdict = v == Verdict::pass && b == Basis::pixels ? Verdict::near : v;
  c.hash.distance = v == Verdict::missing ? -1 : 1;
  c.verdict = v;
  c.basis = b;
  if (b == Basis::pixels) {
    c.baseline_image = true;
    c.diff.width = c.diff.baseline_width = 10;
    c.diff.height = c.diff.baseline_height = 10;
    c.diff.pixels = 100;
    c.diff.differing = v == Verdict::pass ? 1 : 30;
    c.diff.max_diff = v == Verdict::pass ? 2 : 200;
    c.diff.max_x = 3;
    c.diff.max_y = 4;
    c.diff.max_channel = 2;
    c.diff.max_new = 12;
    c.diff.max_baseline = v == Verdict::pass ? 10 : 212;
  }
  return c;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("report: base64 of RFC 4648's test vectors and of every byte value") {
  CHECK(base64("") == "");
  CHECK(base64("f") == "Zg==");
  CHECK(base64("fo") == "Zm8=");
  CHECK(base64("foo") == "Zm9v");
  CHECK(base64("foob") == "Zm9vYg==");
  CHECK(base64("fooba") == "Zm9vYmE=");
  CHECK(base64("foobar") == "Zm9vYmFy");
  std::string all;
  for (int i = 0; i < 256; ++i) all += char(i);
  CHECK(unbase64(base64(all)) == all);
  CHECK(base64(all).substr(0, 8) == "AAECAwQF");
}

TEST_CASE("report: images for what did not match exactly, failures first, capped") {
  const std::vector<OutputCheck> checks = {
      make("a.png", Verdict::pass, Basis::sha256), make("b.png", Verdict::pass, Basis::pixels),
      make("c.png", Verdict::near, Basis::phash), make("d.png", Verdict::fail, Basis::pixels),
      make("e.png", Verdict::missing, Basis::listing), make("f.png", Verdict::unlisted, Basis::listing)};
  CHECK(outputs_with_images(checks) == std::vector<bool>{false, true, true, true, false, true});
  CHECK(outputs_with_images(checks, 2) == std::vector<bool>{false, false, false, true, false, true});
  CHECK(outputs_with_images(checks, 3) == std::vector<bool>{false, false, true, true, false, true});
  CHECK(outputs_with_images(checks, 0) == std::vector<bool>(6, false));
}

TEST_CASE("report: the page holds the verdicts, the numbers and the images, and nothing external") {
  ReportHeader h;
  h.scene = "scenes/a&b.toml";
  h.library = "lib.toml";
  h.baseline_dir = "base";
  h.library_stack = "Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits), x86_64 avx2 (Intel)";
  h.run_stack = "Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 128 bits), x86_64 sse4 (AMD)";
  std::vector<ReportOutput> outputs;
  outputs.push_back({make("s/x/frame_000000.png", Verdict::pass, Basis::sha256), {}});
  const std::string base_png = std::string("\x89PNG\r\n\x1a\nbaseline", 16), new_png("new\0image\xff", 10),
                    diff_png = "difference";
  outputs.push_back({make("s/x/frame_000001.png", Verdict::pass, Basis::pixels), {base_png, new_png, diff_png}});
  outputs.push_back({make("s/<fig>.png", Verdict::fail, Basis::pixels), {base_png, new_png, diff_png}});
  outputs.push_back({make("s/gone.png", Verdict::missing, Basis::listing), {}});
  const std::string page = report_html(h, outputs);

  CHECK(page.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(page.find("cardan check: <span class=\"fail\">FAIL</span>") != std::string::npos);
  CHECK(page.find("4 output(s): 1 passed (SHA-256), 1 passed within the pixel tolerance, 0 near, 2 failed.") !=
        std::string::npos);
  CHECK(page.find("scenes/a&amp;b.toml") != std::string::npos);
  CHECK(page.find("s/&lt;fig&gt;.png") != std::string::npos);
  CHECK(page.find("<fig>") == std::string::npos);
  CHECK(page.find(h.run_stack) != std::string::npos);
  // The rows: verdict, SHA-256, pixels, maximum and where, phash.
  CHECK(page.find("<td>pass (pixels)</td><td>differs</td><td class=\"num\">1 of 100 (1%)</td><td class=\"num\">2 (B at x 3, "
                  "y 4: 12 vs 10)</td><td class=\"num\">1</td>") != std::string::npos);
  CHECK(page.find("frame_000000.png</td><td>pass</td><td>equal</td>") != std::string::npos);
  CHECK(page.find("<td>MISSING</td>") != std::string::npos);
  // Two outputs with three images each, the failure's section before the pixel pass's.
  CHECK(count(page, "src=\"data:image/png;base64,") == 6);
  const auto fail_at = page.find("<section id=\"o2\">"), pass_at = page.find("<section id=\"o1\">");
  REQUIRE(fail_at != std::string::npos);
  REQUIRE(pass_at != std::string::npos);
  CHECK(fail_at < pass_at);
  CHECK(page.find("<section id=\"o0\">") == std::string::npos);
  const std::string marker = "src=\"data:image/png;base64,";
  const auto first = page.find(marker, fail_at) + marker.size();
  CHECK(unbase64(page.substr(first, page.find('"', first) - first)) == base_png);
  for (const char* external : {"<script", "http:", "https:", "<link", "url("}) CHECK(page.find(external) == std::string::npos);

  // All passed: PASS, and no images section.
  const std::string ok = report_html(h, {outputs[0]});
  CHECK(ok.find("cardan check: <span class=\"pass\">PASS</span>") != std::string::npos);
  CHECK(ok.find("<h2>Images</h2>") == std::string::npos);
  // Near fails the page under --strict.
  h.strict = true;
  CHECK(report_html(h, {{make("n.png", Verdict::near, Basis::phash), {}}}).find(">FAIL</span>") != std::string::npos);
  h.strict = false;
  CHECK(report_html(h, {{make("n.png", Verdict::near, Basis::phash), {}}}).find(">PASS</span>") != std::string::npos);
}
