// cardan_plot_bench: times the draw of a nine-panel sheet (3000 x 2000 px, 35000 points per
// panel, synthetic standard-map points so no simulation is involved) and writes it as a PNG;
// with --vector, times writing it as PDF and SVG (layout included) and reports the file sizes;
// with --scanmap, times a heat map of N x N cells (a scanmap's, 2400 x 1800 px at 300 dpi; made-up
// cells, rings of regular and chaotic values) by GL with its PNG, and as PDF, for evenly spaced
// cells (one texel a cell) and for uneven ones (one pixel at a time), with the files' sizes.
//   cardan_plot_bench [out.png] [repeats]
//   cardan_plot_bench --vector [out/plot_bench_sheet] [repeats]     -> .pdf, .svg; median of repeats
//   cardan_plot_bench --scanmap [N] [out/plot_bench_scanmap] [repeats]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "image/png.hpp"
#include "plot/gl_plot.hpp"
#include "gl/context.hpp"
#include "plot/vector_plot.hpp"

using namespace cardan;

namespace {

// Chirikov standard map orbits: a dense, structured point cloud like a Poincare map.
plot::Series standard_map(double k, int points) {
  plot::Series s;
  s.kind = plot::SeriesKind::scatter;
  s.point_size = 0.6;
  const int orbits = 50;
  const double pi = std::acos(-1.0);
  for (int o = 0; o < orbits; ++o) {
    double p = -pi + 2 * pi * (o + 0.5) / orbits, q = 0.3 + 0.05 * o;
    for (int i = 0; i < points / orbits; ++i) {
      p += k * std::sin(q);
      p = std::remainder(p, 2 * pi);
      q = std::remainder(q + p, 2 * pi);
      s.x.push_back(q);
      s.y.push_back(p);
    }
  }
  return s;
}

// The benchmark sheet: nine panels of 35000 points, 3000 x 2000 px at 300 dpi.
plot::Figure sheet() {
  plot::Figure f;
  f.width = 3000;
  f.height = 2000;
  f.dpi = 300;
  f.rows = 3;
  f.columns = 3;
  f.title = "Poincar\xC3\xA9 maps \\phi_2(\\theta_2), \\omega = 0.5 (benchmark data: standard map)";
  f.share_x = f.share_y = plot::Share::all;
  for (int i = 0; i < 9; ++i) {
    plot::Panel p;
    p.x.label = "\\theta_2";
    p.x.unit = "rad";
    p.y.label = "\\phi_2";
    p.y.unit = "rad";
    double k = 0.6 + 0.15 * i;
    p.series.push_back(standard_map(k, 35000));
    char buf[64];
    std::snprintf(buf, sizeof buf, "k = %.3f", k);
    p.corner_label = buf;
    f.panels.push_back(std::move(p));
  }
  return f;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Lays out and writes the sheet as PDF and SVG `repeats` times each; prints medians.
int bench_vector(const plot::Figure& f, const std::string& stem, int repeats) {
  for (plot::VectorFormat format : {plot::VectorFormat::pdf, plot::VectorFormat::svg}) {
    const bool pdf = format == plot::VectorFormat::pdf;
    const std::filesystem::path path = stem + (pdf ? ".pdf" : ".svg");
    std::vector<double> total, layout_s, write_s, cpu;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      std::clock_t c0 = std::clock();
      plot::FontCache fonts;
      plot::FigureLayout layout = plot::layout_figure(f, fonts);
      auto t1 = std::chrono::steady_clock::now();
      plot::write_vector_figure(layout.draw, f.dpi, format, path);
      auto t2 = std::chrono::steady_clock::now();
      layout_s.push_back(std::chrono::duration<double>(t1 - t0).count());
      write_s.push_back(std::chrono::duration<double>(t2 - t1).count());
      total.push_back(std::chrono::duration<double>(t2 - t0).count());
      cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    }
    std::printf("%s: median of %d: %.3f s wall (layout %.3f, write %.3f), %.3f s CPU, %.2f MB -> %s\n",
                pdf ? "pdf" : "svg", repeats, median(total), median(layout_s), median(write_s), median(cpu),
                static_cast<double>(std::filesystem::file_size(path)) / 1e6, path.c_str());
  }
  return 0;
}

// A scanmap-like figure of n x n cells: rings of regular (blue) and chaotic (red) cells; `even`
// false moves one inner edge by a tenth of a cell, so the cells are drawn pixel by pixel.
plot::Figure heat_figure(int n, bool even) {
  plot::Figure f;
  f.width = 2400;
  f.height = 1800;
  f.dpi = 300;
  f.title = "MEGNO over k and \\phi_2(0) (benchmark data: rings)";
  plot::Panel p;
  p.x.label = "k";
  p.y.label = "\\phi_2(0)";
  plot::HeatMap h;
  for (int k = 0; k <= n; ++k) {
    h.x_edges.push_back(33.0 + 4.5 * k / n);
    h.y_edges.push_back(0.31 * k / n);
  }
  if (!even) h.x_edges[1] += 0.1 * (h.x_edges[2] - h.x_edges[1]);
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      const double r = std::hypot(ix - 0.4 * n, iy - 0.6 * n) / n;
      const double v = 0.5 + 0.5 * std::sin(40 * r + 7 * std::sin(0.05 * ix));
      h.colors.push_back(v > 0.6 ? Color{0.8f, 0.2f + 0.3f * static_cast<float>(v), 0.1f, 1} : Color{0.1f, 0.3f, 0.5f + 0.5f * static_cast<float>(v), 1});
    }
  p.x.min = h.x_edges.front();
  p.x.max = h.x_edges.back();
  p.y.min = h.y_edges.front();
  p.y.max = h.y_edges.back();
  p.heat = std::move(h);
  f.panels.push_back(std::move(p));
  return f;
}

// The heat maps by GL (with the PNG written) and as PDF, even and uneven; medians of repeats.
int bench_scanmap(int n, const std::string& stem, int repeats) {
  gl::Context ctx;
  plot::GlPlotter plotter;
  std::printf("GL: %s; %d x %d cells, 2400 x 1800 px\n", ctx.info().renderer.c_str(), n, n);
  for (bool even : {true, false}) {
    const plot::Figure f = heat_figure(n, even);
    const std::string name = stem + (even ? "_cells" : "_pixels");
    std::vector<double> layout_s, gl_s, png_s, pdf_s;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      plot::FontCache fonts;
      plot::FigureLayout layout = plot::layout_figure(f, fonts);
      auto t1 = std::chrono::steady_clock::now();
      const image::Rgba8 im = plotter.draw(layout.draw);
      auto t2 = std::chrono::steady_clock::now();
      image::write_png(name + ".png", im, {.dpi = f.dpi});
      auto t3 = std::chrono::steady_clock::now();
      plot::write_vector_figure(layout.draw, f.dpi, plot::VectorFormat::pdf, name + ".pdf");
      auto t4 = std::chrono::steady_clock::now();
      layout_s.push_back(std::chrono::duration<double>(t1 - t0).count());
      gl_s.push_back(std::chrono::duration<double>(t2 - t1).count());
      png_s.push_back(std::chrono::duration<double>(t3 - t2).count());
      pdf_s.push_back(std::chrono::duration<double>(t4 - t3).count());
    }
    std::printf("%s: median of %d: layout %.3f s, GL + read-back %.3f s, PNG %.3f s (%.2f MB), PDF %.3f s (%.2f MB)\n",
                even ? "even cells, one texel each" : "uneven cells, pixel by pixel", repeats, median(layout_s), median(gl_s),
                median(png_s), static_cast<double>(std::filesystem::file_size(name + ".png")) / 1e6, median(pdf_s),
                static_cast<double>(std::filesystem::file_size(name + ".pdf")) / 1e6);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--scanmap")
    return bench_scanmap(argc > 2 ? std::atoi(argv[2]) : 1024, argc > 3 ? argv[3] : "out/plot_bench_scanmap",
                         argc > 4 ? std::atoi(argv[4]) : 3);
  plot::Figure f = sheet();
  if (argc > 1 && std::string(argv[1]) == "--vector")
    return bench_vector(f, argc > 2 ? argv[2] : "out/plot_bench_sheet", argc > 3 ? std::atoi(argv[3]) : 5);
  std::string out = argc > 1 ? argv[1] : "out/plot_bench_sheet.png";
  int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  gl::Context ctx;
  std::printf("GL: %s\n", ctx.info().renderer.c_str());
  double best = 1e300;
  image::Rgba8 im;
  plot::GlPlotter plotter;   // shaders compiled once, as a render run would
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    std::clock_t c0 = std::clock();
    plot::FontCache fonts;
    plot::FigureLayout layout = plot::layout_figure(f, fonts);
    auto t1 = std::chrono::steady_clock::now();
    im = plotter.draw(layout.draw);
    auto t2 = std::chrono::steady_clock::now();
    double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    double s = std::chrono::duration<double>(t2 - t0).count();
    best = std::min(best, s);
    std::printf("draw %d: %.3f s wall (layout %.3f, GL + read-back %.3f), %.3f s CPU over all threads\n", r + 1, s,
                std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(), cpu);
  }
  auto t0 = std::chrono::steady_clock::now();
  image::write_png(out, im, {.dpi = f.dpi});
  double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("best draw %.3f s for 9 x 35000 points at %dx%d; png %.3f s -> %s\n", best, f.width, f.height, w,
              out.c_str());
  return 0;
}
