// [[output]] figure kinds: keys read through the scene's parser, figures built from plain arrays,
// and (tagged [gl]) drawn sheets and PNG files.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "output/figure_file.hpp"
#include "plot/figure_output.hpp"
#include "scene/canonical.hpp"
#include "plot/gl_plot.hpp"
#include "gl/context.hpp"
#include "scene/error.hpp"
#include "scene/scene.hpp"
#include "paper_chain.hpp"

using namespace cardan;
using namespace cardan::plot;

namespace {

const std::string base = test::paper_double_link + R"([poincare]
periods = 100
transient = 10
[sweep]
key = "model.link[*].stiffness"
values = [33, 34, 35.005, 36]
)";

SceneSpec scene_with(const std::string& outputs) { return parse_scene(base + outputs, "inline.toml"); }

// Synthetic run data: a trajectory and strobe points on a few circles (no simulation).
RunData run_data(double scale, std::size_t links = 2) {
  RunData r;
  std::vector<std::string> cols = state_columns(links);
  std::vector<double> t;
  for (int i = 0; i < 500; ++i) t.push_back(0.1 * i);
  r.trajectory.add("t", t);
  for (std::size_t c = 0; c < cols.size(); ++c) {
    std::vector<double> v;
    for (double ti : t) v.push_back(scale * std::sin(0.7 * ti + c));
    r.trajectory.add(cols[c], v);
  }
  std::vector<double> ts;
  for (int i = 0; i < 2000; ++i) ts.push_back(12.566 * i);
  r.strobe.add("t", ts);
  for (std::size_t c = 0; c < cols.size(); ++c) {
    std::vector<double> v;
    for (int i = 0; i < 2000; ++i) v.push_back(scale * (1 + (i % 4)) * (c % 2 ? std::sin(i * 0.618) : std::cos(i * 0.618)));
    r.strobe.add(cols[c], v);
  }
  return r;
}

FigureData sweep_data(const SceneSpec& s) {
  FigureData d;
  d.run = run_data(0.2);
  for (std::size_t i = 0; i < s.sweep->values.size(); ++i) d.sweep.push_back({s.sweep->values[i], run_data(0.1 * (i + 1)), {}});
  return d;
}

gl::Context& context() {
  static gl::Context ctx;
  return ctx;
}

int dark(const image::Rgba8& im, int x, int y) {
  const std::uint8_t* p = &im.pixels[(static_cast<std::size_t>(y) * im.width + x) * 4];
  return 255 - (p[0] * 299 + p[1] * 587 + p[2] * 114) / 1000;
}

}  // namespace

TEST_CASE("figure kinds say what data they need", "[plot][output]") {
  SceneSpec s = scene_with(R"(
[[output]]
name = "ts"
kind = "timeseries"
components = ["phi1", "theta2"]
[[output]]
name = "map"
kind = "poincare"
[[output]]
name = "sheet"
kind = "sheet"
[[output]]
name = "orbit"
kind = "orbit"
[[output]]
name = "wp"
kind = "workprecision"
)");
  REQUIRE(s.outputs.size() == 5);
  auto needs = [&](std::size_t i) {
    runs::RunPlan plan;
    declare_figure(s, s.outputs[i], plan);
    return plan;
  };
  const runs::RunPlan ts = needs(0);
  CHECK((ts.scene.grids.size() == 1 && !ts.scene.map && !ts.sweep.map && ts.sweep.grids.empty()));
  CHECK(ts.scene.grids[0].size() == 101);   // the samples 0, 0.1, ..., 10 s
  const runs::RunPlan map = needs(1);
  CHECK((map.scene.map && map.scene.grids.empty()));
  const runs::RunPlan sheet = needs(2);
  CHECK((sheet.sweep.map && !sheet.scene.map));
  CHECK(needs(3).sweep.map);
  CHECK_THROWS_WITH(needs(4), Catch::Contains("cardan bench"));   // workprecision: measured by the bench
  for (std::size_t i = 0; i < 5; ++i) CHECK(s.outputs[i].kind == OutputKind::figure);
}

TEST_CASE("bad figure keys fail with file, line and key", "[plot][output]") {
  const std::string outputs_x = R"(
[[output]]
name = "map"
kind = "poincare"
x = "thta2"
)";
  try {
    parse_scene(base + outputs_x, "inline.toml");
    FAIL("no error");
  } catch (const SceneError& e) {
    std::string what = e.what();
    CHECK_THAT(what, Catch::Contains("inline.toml:28"));
    CHECK_THAT(what, Catch::Contains("output[0].x"));
    CHECK_THAT(what, Catch::Contains("theta2"));   // the suggestion
  }
  CHECK_THROWS_WITH(scene_with(R"(
[[output]]
name = "map"
kind = "poincare"
point_sise = 2
)"), Catch::Contains("point_sise"));
  CHECK_THROWS_WITH(scene_with(R"(
[[output]]
name = "s"
kind = "sheet"
label = "k ="
)"), Catch::Contains("{}"));
  CHECK_THROWS_WITH(scene_with(R"(
[[output]]
name = "s"
kind = "phase"
title = "\\unknownname"
)"), Catch::Contains("unknown name"));
  CHECK_THROWS_WITH(scene_with(R"(
[[output]]
name = "s"
kind = "timeserie"
)"), Catch::Contains("output[0].kind: unknown value \"timeserie\", did you mean \"timeseries\"?"));
}

TEST_CASE("a sheet has one panel per sweep value, labelled with it, shared limits", "[plot][output]") {
  SceneSpec s = scene_with(R"(
[figure]
dpi = 150
[[output]]
name = "sheet"
kind = "sheet"
width = 1600
height = 1200
)");
  Figure f = build_figure(s, s.outputs[0], sweep_data(s));
  REQUIRE(f.panels.size() == 4);
  CHECK(f.dpi == 150);
  CHECK(f.rows * f.columns >= 4);
  CHECK(f.panels[0].corner_label == "k = 33");
  CHECK(f.panels[2].corner_label == "k = 35.005");
  CHECK(f.panels[3].corner_label == "k = 36");
  CHECK(f.share_x == Share::all);
  CHECK(f.panels[0].x.label == "\\theta_{2}");
  CHECK(f.panels[0].y.label == "\\phi_{2}");
  CHECK(f.panels[0].series[0].kind == SeriesKind::scatter);
  CHECK(f.title.find("Poincar") == 0);
}

TEST_CASE("a title takes the scene's map fields, so it follows --set", "[plot][output]") {
  SceneSpec s = scene_with(R"(
[[output]]
name = "sheet"
kind = "sheet"
title = "maps at n = {transient} .. {last} of {periods}, \\omega = {omega}"
)");
  Figure f = build_figure(s, s.outputs[0], sweep_data(s));
  CHECK(f.title == "maps at n = 10 .. 99 of 100, \\omega = 0.5");
}

TEST_CASE("angles wrap to (-pi, pi] only when asked, and lines break there", "[plot][output]") {
  const double pi = std::acos(-1.0);
  CHECK(wrap_angle(pi) == Approx(pi));
  CHECK(wrap_angle(-pi) == Approx(pi));
  CHECK(wrap_angle(3 * pi / 2) == Approx(-pi / 2));
  CHECK(wrap_angle(0.25) == 0.25);
  SceneSpec s = scene_with(R"(
[[output]]
name = "p"
kind = "phase"
x = "theta1"
y = "phi1"
wrap = ["theta1"]
[[output]]
name = "q"
kind = "phase"
x = "theta1"
y = "phi1"
)");
  FigureData d;
  std::vector<double> t, th, ph;
  for (int i = 0; i < 100; ++i) {
    t.push_back(i);
    th.push_back(0.2 * i);   // up to 19.8 rad: wraps three times
    ph.push_back(0.1);
  }
  d.run.trajectory.add("t", t);
  d.run.trajectory.add("theta1", th);
  d.run.trajectory.add("phi1", ph);
  Figure wrapped = build_figure(s, s.outputs[0], d);
  const Series& w = wrapped.panels[0].series[0];
  int breaks = 0;
  for (std::size_t k = 0; k < w.x.size(); ++k) {
    if (std::isnan(w.x[k])) {
      ++breaks;
      continue;
    }
    CHECK(w.x[k] > -pi);
    CHECK(w.x[k] <= pi);
  }
  CHECK(breaks == 3);
  CHECK(*wrapped.panels[0].x.min == Approx(-pi));
  Figure plain = build_figure(s, s.outputs[1], d);
  CHECK(plain.panels[0].series[0].x == th);
}

TEST_CASE("data that do not fit the output are named", "[plot][output]") {
  SceneSpec s = scene_with(R"(
[[output]]
name = "ts"
kind = "timeseries"
components = ["phi2"]
)");
  FigureData d;
  d.run.trajectory.add("t", {0, 1});
  d.run.trajectory.add("phi1", {0, 1});
  CHECK_THROWS_WITH(build_figure(s, s.outputs[0], d), Catch::Contains("ts") && Catch::Contains("phi2"));
}

TEST_CASE("the figure kind defaults to the paper's Fig. 2 panels", "[plot][output]") {
  SceneSpec s = scene_with(R"(
[[output]]
name = "fig2"
kind = "figure"
)");
  Figure f = build_figure(s, s.outputs[0], sweep_data(s));
  REQUIRE(f.panels.size() == 3);
  CHECK(f.columns == 3);
  CHECK(f.panels[0].series.size() == 2);   // phi1, theta1 against t
  CHECK(f.panels[1].series[0].kind == SeriesKind::line);
  CHECK(f.panels[2].series[0].kind == SeriesKind::scatter);
  SceneSpec custom = scene_with(R"(
[[output]]
name = "fig4"
kind = "figure"
columns = 2
[[output.panel]]
kind = "timeseries"
[[output.panel]]
kind = "phase"
x = "theta2"
y = "phi2"
title = "link 2"
[[output.panel]]
kind = "poincare"
x = "theta2"
y = "phi2"
)");
  Figure g = build_figure(custom, custom.outputs[0], sweep_data(custom));
  REQUIRE(g.panels.size() == 3);
  CHECK(g.rows == 2);
  CHECK(g.panels[0].series.size() == 4);   // every angle of two links
  CHECK(g.panels[1].title == "link 2");
}

TEST_CASE("work-precision plots are log-log with one line per method", "[plot][output]") {
  SceneSpec s = scene_with(R"(
[[output]]
name = "wp"
kind = "workprecision"
)");
  FigureData d;
  d.methods.push_back({"rk4", {1e-3, 1e-6, 1e-9}, {0.01, 0.1, 1.0}, {1e3, 1e4, 1e5}});
  d.methods.push_back({"dopri5", {1e-4, 1e-8}, {0.02, 0.05}, {2e3, 5e3}});
  Figure f = build_figure(s, s.outputs[0], d);
  REQUIRE(f.panels.size() == 2);
  CHECK(f.panels[0].x.scale == Scale::log);
  CHECK(f.panels[0].y.scale == Scale::log);
  CHECK(f.panels[0].series[0].name == "rk4");
  CHECK(f.panels[0].series[2].name == "dopri5");
}

TEST_CASE("a drawn sheet shows one labelled panel per sweep value", "[plot][output][gl]") {
  SceneSpec s = scene_with(R"(
[[output]]
name = "sheet"
kind = "sheet"
width = 1200
height = 900
dpi = 120
)");
  Figure f = build_figure(s, s.outputs[0], sweep_data(s));
  FontCache fonts;
  FigureLayout l;
  image::Rgba8 im = render_figure(f, l, fonts, &context());
  REQUIRE(l.panels.size() == 4);
  // Each corner label is a text command in its panel's upper-left corner, and drawn there.
  std::vector<std::vector<int>> corners;
  for (const PanelGeometry& g : l.panels) {
    int found = 0;
    for (const DrawCmd& c : l.draw.commands) {
      const auto* t = std::get_if<TextCmd>(&c);
      if (!t) continue;
      int x0 = t->x + t->layout.ink_left, y0 = t->y + t->layout.ink_top;
      if (x0 > g.plot.x0 && x0 < g.plot.x0 + 0.4 * (g.plot.x1 - g.plot.x0) && y0 > g.plot.y0 &&
          y0 < g.plot.y0 + 0.2 * (g.plot.y1 - g.plot.y0))
        ++found;
    }
    CHECK(found == 1);
    // The pixels of the corner: dark ink on a light box.
    std::vector<int> ink;
    int w = static_cast<int>(0.25 * (g.plot.x1 - g.plot.x0)), h = static_cast<int>(0.08 * (g.plot.y1 - g.plot.y0));
    int n = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        int v = dark(im, static_cast<int>(g.plot.x0) + 4 + x, static_cast<int>(g.plot.y0) + 4 + y) > 128;
        ink.push_back(v);
        n += v;
      }
    CHECK(n > 20);
    corners.push_back(ink);
  }
  // Different values, different labels.
  CHECK(corners[0] != corners[2]);
  CHECK(corners[1] != corners[3]);
}

TEST_CASE("figure outputs are PNG files with the dpi in pHYs", "[plot][output][gl]") {
  SceneSpec s = scene_with(R"(
[[output]]
name = "map"
kind = "poincare"
width = 600
height = 450
dpi = 254
)");
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "cardan_plot_test";
  std::filesystem::create_directories(dir);
  std::filesystem::path png = dir / "map.png";
  std::filesystem::remove(png);
  FigureData d;
  d.run = run_data(0.3);
  context().make_current();
  GlPlotter plotter;
  io::Provenance prov = scene_provenance(s);
  output::write_figure_png(build_figure(s, s.outputs[0], d), png, plotter, prov);
  image::Rgba8 back = image::read_png(png);
  // The file records where it came from.
  CHECK(io::from_png_text_chunks(image::read_png_text(png)).fingerprint == prov.fingerprint);
  CHECK(back.width == 600);
  CHECK(back.height == 450);
  std::ifstream in(png, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto at = bytes.find("pHYs");
  REQUIRE(at != std::string::npos);
  auto be32 = [&](std::size_t i) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 3]));
  };
  CHECK(be32(at + 4) == 10000);   // 254 dpi = 10000 px/m
  CHECK(be32(at + 8) == 10000);
  CHECK(bytes[at + 12] == 1);     // unit: metre
  std::filesystem::remove_all(dir);
}
