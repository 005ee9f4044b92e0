// The HTML report of a check (report.hpp): the page is built as one string, every piece of text
// from the run (file names, stack labels, paths) HTML-escaped, every image a data: URI.
#include "hash/report.hpp"

#include <cstdio>

namespace cardan::hash {
namespace {

std::string escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string printf_string(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// Order of the images section: failures, near, pixel passes; others get no images.
int severity(const OutputCheck& c) {
  switch (c.verdict) {
    case Verdict::fail:
    case Verdict::unlisted: return 0;
    case Verdict::near: return 1;
    case Verdict::pass: return c.basis == Basis::pixels ? 2 : -1;
    case Verdict::missing: return -1;
  }
  return -1;
}

// The CSS class of a verdict.
const char* verdict_class(const OutputCheck& c, bool strict) {
  switch (c.verdict) {
    case Verdict::pass: return c.basis == Basis::pixels ? "pixels" : "pass";
    case Verdict::near: return strict ? "fail" : "near";
    default: return "fail";
  }
}

// Why an output failed or passed, in a few words, beyond the table's numbers.
std::string reason(const OutputCheck& c, const ReportHeader& h) {
  switch (c.basis) {
    case Basis::sha256: return "pixel SHA-256 accepted";
    case Basis::pixels: return pixel_summary(c.diff, h.pixels);
    case Basis::size:
      return printf_string("size %dx%d, baseline image %dx%d", c.diff.width, c.diff.height, c.diff.baseline_width,
                    c.diff.baseline_height);
    case Basis::stale_baseline: return "the baseline image is not one of the library's accepted baselines";
    case Basis::phash:
      return printf_string("no baseline image; phash %d bit(s) from the closest accepted baseline (tolerance %d)",
                    c.hash.distance, h.phash_tolerance);
    case Basis::listing:
      return c.verdict == Verdict::missing ? "in the library but not rendered" : "rendered but not in the library";
  }
  return "";
}

std::string data_img(const std::string& png, const char* alt) {
  return "<img src=\"data:image/png;base64," + base64(png) + "\" alt=\"" + alt + "\">";
}

constexpr const char* kStyle = R"(body{font-family:sans-serif;margin:1.5em;color:#222}
h1 .pass,h1 .fail{padding:0 .3em}
table{border-collapse:collapse;margin:.5em 0}
td,th{border:1px solid #ccc;padding:.2em .5em;text-align:left;vertical-align:top;font-size:90%}
td.num{text-align:right;font-variant-numeric:tabular-nums}
.pass{background:#d9f2d9}.pixels{background:#e6f5c8}.near{background:#fff1c2}.fail{background:#f8d0d0}
section{border-top:2px solid #aaa;margin-top:1.5em}
.images{display:flex;gap:8px}
figure{flex:1;min-width:0;margin:0}
figure img{width:100%;image-rendering:pixelated;border:1px solid #888}
figcaption{font-size:85%;color:#555}
code{font-size:95%})";

}  // namespace

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const unsigned v = unsigned(std::uint8_t(bytes[i])) << 16 | unsigned(std::uint8_t(bytes[i + 1])) << 8 |
                       unsigned(std::uint8_t(bytes[i + 2]));
    out += kDigits[v >> 18];
    out += kDigits[(v >> 12) & 63];
    out += kDigits[(v >> 6) & 63];
    out += kDigits[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = unsigned(std::uint8_t(bytes[i])) << 16 | (two ? unsigned(std::uint8_t(bytes[i + 1])) << 8 : 0u);
    out += kDigits[v >> 18];
    out += kDigits[(v >> 12) & 63];
    out += two ? kDigits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::vector<bool> outputs_with_images(const std::vector<OutputCheck>& checks, std::size_t max_outputs) {
  std::vector<bool> shown(checks.size(), false);
  std::size_t n = 0;
  for (int level = 0; level <= 2; ++level)
    for (std::size_t i = 0; i < checks.size() && n < max_outputs; ++i)
      if (severity(checks[i]) == level) {
        shown[i] = true;
        ++n;
      }
  return shown;
}

std::string report_html(const ReportHeader& h, const std::vector<ReportOutput>& outputs) {
  int passed = 0, pixels = 0, near = 0, failed = 0;
  for (const ReportOutput& o : outputs) {
    const OutputCheck& c = o.check;
    if (c.verdict == Verdict::pass) ++(c.basis == Basis::pixels ? pixels : passed);
    else if (c.verdict == Verdict::near) ++near;
    else ++failed;
  }
  const bool ok = failed == 0 && !(h.strict && near > 0);
  std::string s;
  s += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>cardan check: " +
       escape(h.scene) + "</title>\n<style>\n" + kStyle + "\n</style>\n</head>\n<body>\n";
  s += std::string("<h1>cardan check: <span class=\"") + (ok ? "pass\">PASS" : "fail\">FAIL") + "</span></h1>\n";
  s += printf_string("<p id=\"summary\">%zu output(s): %d passed (SHA-256), %d passed within the pixel tolerance, %d near%s, "
              "%d failed.</p>\n",
              outputs.size(), passed, pixels, near, h.strict ? " (failures under --strict)" : "", failed);
  s += "<table>\n";
  s += "<tr><th>scene</th><td><code>" + escape(h.scene) + "</code></td></tr>\n";
  s += "<tr><th>hash library</th><td><code>" + escape(h.library) + "</code></td></tr>\n";
  s += "<tr><th>baseline images</th><td>" +
       (h.baseline_dir.empty() ? std::string("none (phash decides when the SHA-256 differs)")
                               : "<code>" + escape(h.baseline_dir) + "</code>") +
       "</td></tr>\n";
  s += "<tr><th>tolerances</th><td>" +
       (h.baseline_dir.empty() ? std::string()
                               : printf_string("pixels: at most %g%% of the pixels differ, no channel by more than %d; ",
                                        100.0 * h.pixels.fraction, h.pixels.channel)) +
       printf_string("phash: %d bit(s)%s", h.phash_tolerance, h.strict ? " (--strict: near fails)" : "") + "</td></tr>\n";
  s += "<tr><th>baselines from</th><td>" + escape(h.library_stack) + "</td></tr>\n";
  s += "<tr><th>this run</th><td>" + escape(h.run_stack) + "</td></tr>\n";
  s += "</table>\n";

  s += "<h2>Outputs</h2>\n<table id=\"outputs\">\n<tr><th>output</th><th>verdict</th><th>SHA-256</th>"
       "<th>pixels differing</th><th>max channel difference</th><th>phash distance</th></tr>\n";
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const OutputCheck& c = outputs[i].check;
    const bool has_images = !outputs[i].images.new_png.empty();
    const std::string name = escape(c.hash.file);
    s += "<tr class=\"" + std::string(verdict_class(c, h.strict)) + "\"><td>" +
         (has_images ? printf_string("<a href=\"#o%zu\">", i) + name + "</a>" : name) + "</td><td>" + escape(c.name()) + "</td>";
    s += std::string("<td>") + (c.verdict == Verdict::missing ? "" : c.basis == Basis::sha256 ? "equal" : "differs") +
         "</td>";
    if (c.baseline_image && c.diff.same_size()) {
      s += printf_string("<td class=\"num\">%llu of %llu (%.3g%%)</td>", static_cast<unsigned long long>(c.diff.differing),
                  static_cast<unsigned long long>(c.diff.pixels), 100.0 * c.diff.fraction());
      s += c.diff.max_channel >= 0
               ? printf_string("<td class=\"num\">%d (%c at x %d, y %d: %d vs %d)</td>", c.diff.max_diff,
                        "RGBA"[c.diff.max_channel], c.diff.max_x, c.diff.max_y, c.diff.max_new, c.diff.max_baseline)
               : std::string("<td class=\"num\">0</td>");
    } else if (c.baseline_image) {
      s += "<td colspan=\"2\">" + escape(reason(c, h)) + "</td>";
    } else {
      s += "<td>not compared</td><td></td>";
    }
    s += c.hash.distance >= 0 ? printf_string("<td class=\"num\">%d</td>", c.hash.distance) : std::string("<td></td>");
    s += "</tr>\n";
  }
  s += "</table>\n";

  std::vector<std::size_t> order;
  for (int level = 0; level <= 2; ++level)
    for (std::size_t i = 0; i < outputs.size(); ++i)
      if (severity(outputs[i].check) == level) order.push_back(i);
  std::size_t shown = 0;
  for (std::size_t i : order) shown += !outputs[i].images.new_png.empty();
  if (!order.empty()) {
    s += "<h2>Images</h2>\n";
    s += printf_string("<p>Outputs that did not match an accepted SHA-256, the worst first: %zu, of which %zu with images.",
                order.size(), shown);
    if (shown < order.size()) s += " The others are in the table above.";
    s += " The difference is the baseline dimmed where the pixels are equal and red, brighter with the largest "
         "channel difference (full red from 20 levels), where they differ.</p>\n";
  }
  for (std::size_t i : order) {
    const ReportOutput& o = outputs[i];
    if (o.images.new_png.empty()) continue;
    const OutputCheck& c = o.check;
    s += printf_string("<section id=\"o%zu\">\n", i);
    s += "<h3><span class=\"" + std::string(verdict_class(c, h.strict)) + "\">" + escape(c.name()) + "</span> " +
         escape(c.hash.file) + "</h3>\n";
    s += "<p>" + escape(reason(c, h));
    if (c.hash.distance >= 0 && c.basis != Basis::phash) s += printf_string("; phash %d bit(s)", c.hash.distance);
    s += "</p>\n<div class=\"images\">\n";
    if (!o.images.baseline_png.empty())
      s += "<figure>" + data_img(o.images.baseline_png, "baseline") + "<figcaption>baseline</figcaption></figure>\n";
    s += "<figure>" + data_img(o.images.new_png, "new") + "<figcaption>new</figcaption></figure>\n";
    if (!o.images.difference_png.empty())
      s += "<figure>" + data_img(o.images.difference_png, "difference") +
           "<figcaption>difference (amplified)</figcaption></figure>\n";
    s += "</div>\n</section>\n";
  }
  s += "</body>\n</html>\n";
  return s;
}

}  // namespace cardan::hash
