// Overlay panels (overlay.hpp): the animation's record -> samples (t, x) in time order, and the
// strobe points -> per frame, the samples with t <= t_frame (binary search) -> a small
// Figure (or a text DrawList) -> GlPlotter::draw_onto the frame's own framebuffer, in the
// panel's rectangle: the panel's background and then each of its strokes, points and glyphs
// blended over the frame by the GL (out = src a + dst (1 - a) per channel, in llvmpipe's 8-bit
// fixed point), the same bytes on every run. A growing series (phase with no window: the thinned
// trace, whose points but the last are final; the strobe points) goes into a panel-sized layer
// as it grows (background, then each new piece of the series, premultiplied), composited over the
// frame (out = layer + dst (1 - layer alpha)) before the rest of the panel: the trace's last
// segment, the marker, axes and text. Drawing the pieces in turn gives the layer's bytes drawing
// them at once gives, so the frames do not depend on the order they are drawn in.
#include "plot/overlay.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "gl/gl.hpp"
#include "integrate/time_grid.hpp"
#include "io/format.hpp"
#include "model/energy.hpp"
#include "model/model.hpp"
#include "plot/figure.hpp"
#include "plot/figure_output.hpp"
#include "plot/gl_plot.hpp"
#include "plot/layout.hpp"
#include "text/text.hpp"

namespace cardan::plot {

namespace {

constexpr double kPi = 3.14159265358979323846;
// A panel of the scene and where it lands in the frame.
struct PanelSpec : OverlaySpec {
  int x0 = 0, y0 = 0, width = 0, height = 0;   // px in the frame
};

// Column index of a state column name in x (state_columns order), or -1 for "t".
int column_index(const std::vector<std::string>& names, const std::string& c) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == c) return static_cast<int>(i);
  return -1;
}

// The trace spacing: simulation.sample_dt, or the smallest dt of the panels.
double trace_dt(const SceneSpec& scene, const AnimationSpec& a) {
  double dt = scene.simulation.sample_dt;
  for (const OverlaySpec& p : a.overlays)
    if (p.dt) dt = std::min(dt, *p.dt);
  return dt;
}

bool has_kind(const AnimationSpec& a, OverlayKind k) {
  return std::any_of(a.overlays.begin(), a.overlays.end(), [&](const OverlaySpec& p) { return p.kind == k; });
}

// Trace samples i dt before the first frame (the frames are trace samples too).
runs::Grid trace_grid(const SceneSpec& scene, const AnimationSpec& a) {
  runs::Grid g;
  if (!has_kind(a, OverlayKind::phase) && !has_kind(a, OverlayKind::timeseries)) return g;
  const double dt = trace_dt(scene, a), t_first = a.t_start;
  for (std::int64_t i = 0;; ++i) {
    const double ti = static_cast<double>(i) * dt;
    if (ti >= t_first) break;
    g.push_back(ti);
  }
  return g;
}

// Strobe times t_n = (phase + n) T <= the last frame, n >= the [poincare] transient.
runs::Grid strobe_grid(const SceneSpec& scene, const AnimationSpec& a, double t_last) {
  runs::Grid g;
  if (!has_kind(a, OverlayKind::poincare)) return g;
  const double T = drive_period(scene.model.omega);
  const double phase = scene.poincare ? scene.poincare->phase : 0.0;
  for (std::int64_t n = scene.poincare ? scene.poincare->transient : 0;; ++n) {
    const double tn = (phase + static_cast<double>(n)) * T;
    if (tn > t_last + 1e-9) break;
    if (tn >= 0) g.push_back(tn);
  }
  return g;
}

// [lo, hi] of the finite values, widened by 4 % per side (and to a nonzero span).
std::pair<double, double> padded_range(const std::vector<double>& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double a : v)
    if (std::isfinite(a)) lo = std::min(lo, a), hi = std::max(hi, a);
  if (!(lo <= hi)) return {-1, 1};
  double pad = 0.04 * (hi - lo);
  if (pad == 0) pad = std::max(1e-3, 0.05 * std::fabs(lo));
  return {lo - pad, hi + pad};
}

// A frame-sized framebuffer an image is uploaded into, drawn on and read back from (rows bottom
// up, as the renderer reads frames back), for draw(frame, pixels).
class ImageTarget {
 public:
  ImageTarget(int width, int height) : width_(width), height_(height) {
    gl::GenTextures(1, &texture_);
    gl::BindTexture(GL_TEXTURE_2D, texture_);
    gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    gl::GenFramebuffers(1, &fbo_);
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl::FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
    const GLenum status = gl::CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      release();
      throw gl::GlError("overlay image framebuffer is incomplete (status " + std::to_string(status) + ")");
    }
    gl::check_error("allocating the overlay image framebuffer");
  }
  ~ImageTarget() { release(); }
  ImageTarget(const ImageTarget&) = delete;
  ImageTarget& operator=(const ImageTarget&) = delete;

  // Copies `im` in and binds the framebuffer for drawing, viewport the whole image.
  void upload(const image::Rgba8& im) const {
    gl::BindTexture(GL_TEXTURE_2D, texture_);
    gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl::TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, im.pixels.data());
    gl::BindTexture(GL_TEXTURE_2D, 0);
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl::Viewport(0, 0, width_, height_);
  }
  void read(image::Rgba8& im) const {
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    gl::ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl::ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, im.pixels.data());
    gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl::check_error("reading the overlay image back");
  }

 private:
  void release() {
    if (fbo_) gl::DeleteFramebuffers(1, &fbo_);
    if (texture_) gl::DeleteTextures(1, &texture_);
    fbo_ = texture_ = 0;
  }
  int width_, height_;
  GLuint fbo_ = 0, texture_ = 0;
};

std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

struct AnimationOverlay::Impl {
  std::vector<PanelSpec> specs;
  std::vector<std::string> names;          // state columns
  std::vector<double> frame_times;
  // Samples in time order: t, the state, whether a strobe point.
  std::vector<double> t;
  std::vector<std::vector<double>> x;      // x[c][i]: column c at sample i
  std::vector<double> strobe_t;
  std::vector<std::vector<double>> strobe_x;
  std::vector<std::size_t> frame_sample;   // sample index of each frame time
  std::vector<double> h;                   // Jacobi integral at each frame
  std::string k_text, omega_text;
  double dpi = 96;
  int frame_width = 0, frame_height = 0;
  // Limits over the whole animation, per panel (fixed unless the scene sets them).
  std::vector<std::array<double, 4>> limits;

  FontCache fonts;
  std::unique_ptr<GlPlotter> plotter;
  std::unique_ptr<ImageTarget> image_target;   // draw(frame, pixels) only
  // A panel whose series only grows (a phase trace since t = 0, the strobe points) keeps its
  // background and the final part of the series in a layer, and draws only what is new.
  struct Kept {
    std::unique_ptr<PlotLayer> layer;
    std::size_t frame = SIZE_MAX;   // the frame the layer was brought up to
    std::size_t points = 0;         // points of the growing series in it
  };
  std::vector<Kept> kept;           // one per panel

  static bool grows(const PanelSpec& p) {
    return p.kind == OverlayKind::poincare || (p.kind == OverlayKind::phase && p.window <= 0);
  }

  // Brings panel k's layer up to frame i (from scratch when going back) and returns what is
  // drawn over it: the trace's last segment and the marker, the axes and the text.
  DrawList over_layer(std::size_t k, std::size_t i) {
    const PanelSpec& p = specs[k];
    Kept& c = kept[k];
    const Points all = growing(k, i);
    const std::size_t n = all.x.size();
    // The trace's last point is the current state, the strobe points are all final.
    const std::size_t final_points = p.kind == OverlayKind::phase ? (n > 0 ? n - 1 : 0) : n;
    if (!c.layer) c.layer = std::make_unique<PlotLayer>(p.width, p.height);
    const bool fresh = c.frame == SIZE_MAX || i < c.frame;
    if (fresh) {
      c.layer->clear();
      c.points = 0;
    }
    if (fresh || final_points > c.points) {
      // A trace piece starts at the last point already drawn, so it joins as the whole would.
      const std::size_t from = p.kind == OverlayKind::phase && c.points > 0 ? c.points - 1 : c.points;
      DrawList add = layout_figure(figure(k, i, all, from, final_points, false), fonts).draw;
      // The series is the first command (no figure title, no grid): keep it alone.
      if (add.commands.empty() || std::holds_alternative<TextCmd>(add.commands.front()) ||
          std::holds_alternative<FillCmd>(add.commands.front()))
        throw std::logic_error("overlay: the panel's series is not its first draw command");
      add.commands.resize(1);
      if (!fresh) add.background.a = 0;
      plotter->draw_into(*c.layer, add);
      c.points = final_points;
    }
    c.frame = i;
    const std::size_t rest = p.kind == OverlayKind::phase ? (n >= 2 ? n - 2 : 0) : n;
    DrawList over = layout_figure(figure(k, i, all, rest, n, true), fonts).draw;
    over.background.a = 0;
    return over;
  }

  // Values of column `c` (or t) over samples [i0, i1).
  std::vector<double> slice(const std::string& c, std::size_t i0, std::size_t i1, bool wrap) const {
    const int k = column_index(names, c);
    const std::vector<double>& src = k < 0 ? t : x[static_cast<std::size_t>(k)];
    std::vector<double> out(src.begin() + static_cast<std::ptrdiff_t>(i0), src.begin() + static_cast<std::ptrdiff_t>(i1));
    if (wrap && is_angle_column(c))
      for (double& v : out) v = wrap_angle(v);
    return out;
  }
  std::vector<double> strobe_slice(const std::string& c, std::size_t n, bool wrap) const {
    const int k = column_index(names, c);
    const std::vector<double>& src = k < 0 ? strobe_t : strobe_x[static_cast<std::size_t>(k)];
    std::vector<double> out(src.begin(), src.begin() + static_cast<std::ptrdiff_t>(n));
    if (wrap && is_angle_column(c))
      for (double& v : out) v = wrap_angle(v);
    return out;
  }
  // First sample of the window ending at sample i.
  std::size_t window_start(const PanelSpec& p, std::size_t i) const {
    if (p.window <= 0) return 0;
    const double t0 = t[i] - p.window;
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t0 - 1e-12) - t.begin());
  }

  Figure base(const PanelSpec& p) const {
    Figure f;
    f.width = p.width;
    f.height = p.height;
    f.dpi = dpi;
    f.background = {1, 1, 1, static_cast<float>(p.opacity)};
    f.font_size = p.font_size;
    f.label_size = p.font_size + 1;
    f.title_size = p.font_size + 1;
    f.margin = 4;
    f.frame_width = 0.6;
    f.tick_length = 2.5;
    return f;
  }

  // Drops points closer than (tx, ty) in both coordinates to the last one kept (about half a
  // pixel: the stroke looks the same and llvmpipe draws a dense trace in a fraction of the time).
  static void thin(std::vector<double>& xs, std::vector<double>& ys, double tx, double ty) {
    if (xs.size() < 3) return;
    std::size_t kept = 1;
    for (std::size_t k = 1; k + 1 < xs.size(); ++k)
      if (std::fabs(xs[k] - xs[kept - 1]) > tx || std::fabs(ys[k] - ys[kept - 1]) > ty) {
        xs[kept] = xs[k];
        ys[kept] = ys[k];
        ++kept;
      }
    xs[kept] = xs.back();
    ys[kept] = ys.back();
    xs.resize(kept + 1);
    ys.resize(kept + 1);
  }

  static Series line(std::vector<double> xs, std::vector<double> ys, bool xw, bool yw) {
    Series s;
    s.kind = SeriesKind::line;
    s.width = 0.8;
    // Break the line where a wrapped angle jumps by 2 pi.
    for (std::size_t k = 1; k < xs.size(); ++k)
      if ((xw && std::fabs(xs[k] - xs[k - 1]) > kPi) || (yw && std::fabs(ys[k] - ys[k - 1]) > kPi)) {
        xs.insert(xs.begin() + static_cast<std::ptrdiff_t>(k), std::numeric_limits<double>::quiet_NaN());
        ys.insert(ys.begin() + static_cast<std::ptrdiff_t>(k), std::numeric_limits<double>::quiet_NaN());
        ++k;
      }
    s.x = std::move(xs);
    s.y = std::move(ys);
    return s;
  }
  static Series marker(double xv, double yv, Color c, double size) {
    Series s;
    s.kind = SeriesKind::scatter;
    s.x = {xv};
    s.y = {yv};
    s.auto_color = false;
    s.color = c;
    s.point_size = size;
    return s;
  }

  // The growing series of panel k (phase, poincare) at frame i: the thinned trace, its last point
  // the current state and the others final (thinning keeps a point by the last kept one before
  // it); or the strobe points gathered so far, the last the latest.
  struct Points {
    std::vector<double> x, y;
  };
  Points growing(std::size_t k, std::size_t i) const {
    const PanelSpec& p = specs[k];
    const auto& lim = limits[k];
    Points pts;
    if (p.kind == OverlayKind::phase) {
      const std::size_t s = frame_sample[i], i0 = window_start(p, s);
      pts.x = slice(p.x, i0, s + 1, p.wrap);
      pts.y = slice(p.y, i0, s + 1, p.wrap);
      thin(pts.x, pts.y, 0.5 * (lim[1] - lim[0]) / p.width, 0.5 * (lim[3] - lim[2]) / p.height);
    } else if (p.kind == OverlayKind::poincare) {
      const double tf = frame_times[i];
      const auto n = static_cast<std::size_t>(std::upper_bound(strobe_t.begin(), strobe_t.end(), tf + 1e-9) - strobe_t.begin());
      pts.x = strobe_slice(p.x, n, p.wrap);
      pts.y = strobe_slice(p.y, n, p.wrap);
    }
    return pts;
  }

  // The figure of panel k at frame i, whole.
  Figure figure(std::size_t k, std::size_t i) const {
    const PanelSpec& p = specs[k];
    if (p.kind == OverlayKind::timeseries) return figure(k, i, {}, 0, 0, true);
    const Points pts = growing(k, i);
    return figure(k, i, pts, 0, pts.x.size(), true);
  }

  // The figure of panel k at frame i with points [from, to) of its growing series `all` (phase,
  // poincare: growing(k, i)), and the current point marked when `mark`.
  Figure figure(std::size_t k, std::size_t i, const Points& all, std::size_t from, std::size_t to, bool mark) const {
    const PanelSpec& p = specs[k];
    const std::size_t s = frame_sample[i];
    Figure f = base(p);
    Panel panel;
    panel.title = p.title;
    panel.legend.show = false;
    const auto& lim = limits[k];
    panel.x.min = lim[0], panel.x.max = lim[1], panel.y.min = lim[2], panel.y.max = lim[3];
    const Color red{0.85f, 0.1f, 0.1f, 1};
    if (p.kind == OverlayKind::phase || p.kind == OverlayKind::poincare) {
      panel.x.label = column_label(p.x);
      panel.x.unit = column_unit(p.x);
      panel.y.label = column_label(p.y);
      panel.y.unit = column_unit(p.y);
    }
    const auto part = [&](const std::vector<double>& v) {
      return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(std::min(from, v.size())),
                                 v.begin() + static_cast<std::ptrdiff_t>(std::min(to, v.size())));
    };
    const bool any = !all.x.empty();
    if (p.kind == OverlayKind::phase) {
      panel.series.push_back(line(part(all.x), part(all.y), p.wrap && is_angle_column(p.x), p.wrap && is_angle_column(p.y)));
      panel.series.back().auto_color = false;
      panel.series.back().color = {0.0f, 0.45f, 0.70f, 1};
      if (mark && any) panel.series.push_back(marker(all.x.back(), all.y.back(), red, std::max(4.0, 5.0 * 72.0 / dpi)));
    } else if (p.kind == OverlayKind::poincare) {
      Series pts;
      pts.kind = SeriesKind::scatter;
      pts.x = part(all.x);
      pts.y = part(all.y);
      pts.auto_color = false;
      pts.color = {0, 0, 0, 1};
      pts.point_size = std::max(1.8, 2.5 * 72.0 / dpi);   // at least 2.5 px
      panel.series.push_back(std::move(pts));
      if (mark && any) panel.series.push_back(marker(all.x.back(), all.y.back(), red, std::max(3.5, 4.5 * 72.0 / dpi)));
    } else {  // timeseries
      const std::size_t i0 = window_start(p, s);
      panel.x.label = "t";
      panel.x.unit = "s";
      panel.x.min = p.window > 0 ? t[s] - p.window : lim[0];
      panel.x.max = p.window > 0 ? t[s] : lim[1];
      if (!(*panel.x.min < *panel.x.max)) panel.x.max = *panel.x.min + 1;
      panel.y.label = p.components.size() == 1 ? column_label(p.components[0]) : "";
      panel.y.unit = "rad";
      panel.legend.show = p.components.size() > 1;
      panel.legend.automatic = false;
      panel.legend.corner = Corner::upper_left;
      for (std::size_t c = 0; c < p.components.size(); ++c) {
        const std::string& col = p.components[c];
        auto ts = slice("t", i0, s + 1, false), ys = slice(col, i0, s + 1, p.wrap);
        const double cy = ys.back();
        thin(ts, ys, 0.5 * (*panel.x.max - *panel.x.min) / p.width, 0.5 * (lim[3] - lim[2]) / p.height);
        Series l = line(std::move(ts), std::move(ys), false, p.wrap && is_angle_column(col));
        l.name = column_label(col);
        l.auto_color = false;
        l.color = cycle_color(c);
        panel.series.push_back(std::move(l));
        panel.series.push_back(marker(t[s], cy, cycle_color(c), std::max(3.5, 4.5 * 72.0 / dpi)));
      }
    }
    f.panels.push_back(std::move(panel));
    return f;
  }

  // The text panel's draw list at frame i.
  DrawList text_list(const PanelSpec& p, std::size_t i) {
    DrawList list;
    list.width = p.width;
    list.height = p.height;
    list.background = {1, 1, 1, static_cast<float>(p.opacity)};
    const int px = std::max(6, static_cast<int>(std::lround(p.font_size * dpi / 72.0)));
    const std::string label = "t = " + fixed(frame_times[i], 2) + " s    " + k_text + "    \\omega = " + omega_text +
                              " rad/s    h = " + fixed(h[i], 4) + " J";
    TextCmd cmd;
    cmd.layout = fonts.layout(label, FontFace::sans, px);
    cmd.x = std::max(2, static_cast<int>(std::lround(0.4 * px)));
    cmd.y = static_cast<int>(std::lround(0.5 * (p.height + cmd.layout.ascent - cmd.layout.descent)));
    cmd.color = {0, 0, 0, 1};
    list.commands.push_back(std::move(cmd));
    return list;
  }
};

std::vector<runs::Grid> AnimationOverlay::grids(const SceneSpec& scene, const OutputSpec& output) {
  const AnimationSpec& a = output.animation;
  if (a.overlays.empty()) return {};
  return {trace_grid(scene, a), strobe_grid(scene, a, a.frame_time(a.frames() - 1))};
}

AnimationOverlay::AnimationOverlay(const SceneSpec& scene, const OutputSpec& output, const runs::Record& record)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const AnimationSpec& a = output.animation;
  const int width = a.width, height = a.height;
  const std::size_t links = std::max<std::size_t>(1, scene.model.links.size());
  m.names = state_columns(links);
  m.frame_width = width;
  m.frame_height = height;
  m.dpi = 96.0 * height / 720.0;
  m.frame_times = frame_times(a.t_start, a.fps, a.frames());

  for (const OverlaySpec& o : a.overlays) {
    PanelSpec p;
    static_cast<OverlaySpec&>(p) = o;
    p.width = std::max(16, static_cast<int>(std::lround(o.size[0] * width)));
    p.height = std::max(16, static_cast<int>(std::lround(o.size[1] * height)));
    if (o.kind == OverlayKind::text && !o.size_given) p.height = static_cast<int>(std::lround(2.0 * o.font_size * m.dpi / 72.0));
    const int mg = static_cast<int>(std::lround(o.margin * height));
    const bool right = o.corner == Corner::upper_right || o.corner == Corner::lower_right;
    const bool lower = o.corner == Corner::lower_left || o.corner == Corner::lower_right;
    p.x0 = right ? width - mg - p.width : mg;
    p.y0 = lower ? height - mg - p.height : mg;
    if (o.position) {
      p.x0 = static_cast<int>(std::lround((*o.position)[0] * width));
      p.y0 = static_cast<int>(std::lround((*o.position)[1] * height));
    }
    m.specs.push_back(std::move(p));
  }

  // The samples from the record: the trace before the first frame, then the frames; the strobe points.
  const std::vector<runs::Grid> g = grids(scene, output);
  const Model& model = *record.model;
  const std::size_t dofs = static_cast<std::size_t>(model.dofs());
  m.x.assign(m.names.size(), {});
  m.strobe_x.assign(m.names.size(), {});
  const auto push_sample = [&](double ti, std::span<const double> xs) {
    m.t.push_back(ti);
    for (std::size_t c = 0; c < m.names.size(); ++c) m.x[c].push_back(xs[c]);
  };
  const std::vector<std::size_t> trace = record.rows(g[0]), frames = record.rows(m.frame_times), strobe = record.rows(g[1]);
  for (std::size_t k = 0; k < trace.size(); ++k) push_sample(g[0][k], record.state(trace[k]));
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto xs = record.state(frames[k]);
    push_sample(m.frame_times[k], xs);
    m.frame_sample.push_back(m.t.size() - 1);
    m.h.push_back(energies(model, xs.first(dofs), xs.subspan(dofs, dofs), m.frame_times[k]).h);
  }
  for (std::size_t k = 0; k < strobe.size(); ++k) {
    const auto xs = record.state(strobe[k]);
    m.strobe_t.push_back(g[1][k]);
    for (std::size_t c = 0; c < m.names.size(); ++c) m.strobe_x[c].push_back(xs[c]);
  }
  const double t_last = m.frame_times.empty() ? 0.0 : m.frame_times.back();

  // The text's constants: k (one value if all joints share it) and omega.
  bool same = true;
  for (const auto& l : scene.model.links) same = same && l.stiffness == scene.model.links.front().stiffness;
  if (same && !scene.model.links.empty()) {
    m.k_text = "k = " + format_number(scene.model.links.front().stiffness) + " N m/rad";
  } else {
    for (std::size_t i = 0; i < scene.model.links.size(); ++i)
      m.k_text += std::string(i ? "  " : "") + "k_" + std::to_string(i + 1) + " = " + format_number(scene.model.links[i].stiffness);
    m.k_text += " N m/rad";
  }
  m.omega_text = format_number(scene.model.omega);

  // Fixed limits over what the animation will show.
  const std::size_t first_sample = m.frame_sample.empty() ? 0 : m.frame_sample.front();
  for (const PanelSpec& p : m.specs) {
    std::array<double, 4> lim{0, 1, 0, 1};
    if (p.kind == OverlayKind::phase || p.kind == OverlayKind::poincare) {
      std::vector<double> xs, ys;
      if (p.kind == OverlayKind::poincare && !m.strobe_t.empty()) {
        xs = m.strobe_slice(p.x, m.strobe_t.size(), p.wrap);
        ys = m.strobe_slice(p.y, m.strobe_t.size(), p.wrap);
      } else {
        const std::size_t i0 = m.window_start(p, first_sample);
        xs = m.slice(p.x, i0, m.t.size(), p.wrap);
        ys = m.slice(p.y, i0, m.t.size(), p.wrap);
      }
      auto [x0, x1] = padded_range(xs);
      auto [y0, y1] = padded_range(ys);
      if (p.wrap && is_angle_column(p.x)) x0 = -kPi, x1 = kPi;
      if (p.wrap && is_angle_column(p.y)) y0 = -kPi, y1 = kPi;
      lim = {p.x_min.value_or(x0), p.x_max.value_or(x1), p.y_min.value_or(y0), p.y_max.value_or(y1)};
    } else if (p.kind == OverlayKind::timeseries) {
      const std::size_t i0 = m.window_start(p, first_sample);
      std::vector<double> all;
      for (const std::string& c : p.components) {
        auto v = m.slice(c, i0, m.t.size(), p.wrap);
        all.insert(all.end(), v.begin(), v.end());
      }
      auto [y0, y1] = padded_range(all);
      lim = {m.t.empty() ? 0 : m.t[i0], t_last > 0 ? t_last : 1, p.y_min.value_or(y0), p.y_max.value_or(y1)};
    }
    if (!(lim[0] < lim[1])) lim[1] = lim[0] + 1;
    if (!(lim[2] < lim[3])) lim[3] = lim[2] + 1;
    m.limits.push_back(lim);
  }

  m.plotter = std::make_unique<GlPlotter>();
  m.kept.resize(m.specs.size());
}

AnimationOverlay::~AnimationOverlay() = default;

std::size_t AnimationOverlay::panels() const { return impl_->specs.size(); }

std::array<int, 4> AnimationOverlay::panel_rect(std::size_t k) const {
  const PanelSpec& p = impl_->specs.at(k);
  return {p.x0, p.y0, p.width, p.height};
}

void AnimationOverlay::draw(std::int64_t frame) {
  Impl& m = *impl_;
  const auto i = static_cast<std::size_t>(frame);
  if (i >= m.frame_sample.size()) throw std::out_of_range("AnimationOverlay::draw: no frame " + std::to_string(frame));
  using Clock = std::chrono::steady_clock;
  static const bool prof = std::getenv("CARDAN_OVERLAY_PROFILE") != nullptr;
  // Profiling waits for the GL before and after each panel, so "draw" is its rasterisation too.
  if (prof) {
    gl::Finish();
    std::fprintf(stderr, "overlay frame %lld:", static_cast<long long>(frame));
  }
  for (std::size_t k = 0; k < m.specs.size(); ++k) {
    const PanelSpec& p = m.specs[k];
    const auto t0 = Clock::now();
    const bool layered = Impl::grows(p);
    // Batched: on llvmpipe a panel's 30 to 40 separate draws cost more than its pixels.
    const DrawList one = batch_draws(p.kind == OverlayKind::text ? m.text_list(p, i)
                                     : layered                  ? m.over_layer(k, i)
                                                                : layout_figure(m.figure(k, i), m.fonts).draw);
    const auto t1 = Clock::now();
    if (layered) m.plotter->draw_layer_onto(*m.kept[k].layer, p.x0, p.y0, m.frame_height);
    m.plotter->draw_onto(one, p.x0, p.y0, m.frame_height);
    if (prof) {
      gl::Finish();
      std::fprintf(stderr, "%s %s: layout %.2f draw %.2f ms", k ? "," : "",
                   std::string(name_of(p.kind, overlay_kind_names)).c_str(),
                   1e3 * std::chrono::duration<double>(t1 - t0).count(),
                   1e3 * std::chrono::duration<double>(Clock::now() - t1).count());
    }
  }
  if (prof) std::fputc('\n', stderr);
}

void AnimationOverlay::draw(std::int64_t frame, image::Rgba8& pixels) {
  Impl& m = *impl_;
  if (pixels.width != m.frame_width || pixels.height != m.frame_height)
    throw std::invalid_argument("AnimationOverlay::draw: the image is " + std::to_string(pixels.width) + "x" +
                                std::to_string(pixels.height) + ", the animation " + std::to_string(m.frame_width) +
                                "x" + std::to_string(m.frame_height));
  if (!m.image_target) m.image_target = std::make_unique<ImageTarget>(m.frame_width, m.frame_height);
  m.image_target->upload(pixels);
  draw(frame);
  m.image_target->read(pixels);
}

}  // namespace cardan::plot
