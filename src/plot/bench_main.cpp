// cardan_plot_bench: times the draw of a nine-panel sheet (3000 x 2000 px, 35000 points per
// panel, synthetic standard-map points so no simulation is involved) and writes it as a PNG;
// with --vector, times writing it as PDF and SVG (layout included) and reports the file sizes.
//   cardan_plot_bench [out.png] [repeats]
//   cardan_plot_bench --vector [out/plot_bench_sheet] [repeats]     -> .pdf, .svg; median of repeats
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

}  // namespace

int main(int argc, char** argv) {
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
