#include "scene/canonical.hpp"

#include "io/format.hpp"
#include "io/sha256.hpp"
#include "io/version.hpp"

namespace cardan {

namespace {

class Lines {
 public:
  std::vector<std::string> out;
  void num(const std::string& key, double v) { out.push_back(key + " = " + format_number(v)); }
  void integer(const std::string& key, std::int64_t v) { out.push_back(key + " = " + std::to_string(v)); }
  void flag(const std::string& key, bool v) { out.push_back(key + " = " + (v ? "true" : "false")); }
  void str(const std::string& key, const std::string& v) { out.push_back(key + " = " + quoted(v)); }
  void word(const std::string& key, std::string_view v) { out.push_back(key + " = \"" + std::string(v) + "\""); }
  void opt(const std::string& key, const std::optional<double>& v) {
    if (v) num(key, *v);
  }
  void nums(const std::string& key, const double* v, std::size_t n) {
    std::string s = key + " = [";
    for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + format_number(v[i]);
    out.push_back(s + "]");
  }
  template <std::size_t N>
  void nums(const std::string& key, const std::array<double, N>& v) { nums(key, v.data(), N); }
  void nums(const std::string& key, const std::vector<double>& v) { nums(key, v.data(), v.size()); }
  void strs(const std::string& key, const std::vector<std::string>& v) {
    std::string s = key + " = [";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quoted(v[i]);
    out.push_back(s + "]");
  }
  template <class E, std::size_t N>
  void words(const std::string& key, const std::vector<E>& v, const std::array<std::string_view, N>& names) {
    std::string s = key + " = [";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + std::string(name_of(v[i], names)) + "\"";
    out.push_back(s + "]");
  }
  void color(const std::string& key, const Color& c) {
    nums(key, std::array<double, 4>{c.r, c.g, c.b, c.a});
  }

 private:
  static std::string quoted(const std::string& v) {
    std::string s = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') s += '\\';
      if (c == '\n') {
        s += "\\n";
        continue;
      }
      s += c;
    }
    return s + "\"";
  }
};

void camera(Lines& L, const std::string& k, const CameraSpec& c) {
  L.word(k + ".framing", name_of(c.framing, framing_names));
  if (c.position) L.nums(k + ".position", *c.position);
  L.nums(k + ".target", c.target);
  L.num(k + ".azimuth_deg", c.azimuth_deg);
  L.num(k + ".elevation_deg", c.elevation_deg);
  L.nums(k + ".up", c.up);
  L.num(k + ".fov_deg", c.fov_deg);
  L.num(k + ".margin", c.margin);
}

void panel(Lines& L, const std::string& k, const PanelSpec& p) {
  L.word(k + ".kind", name_of(p.kind, panel_kind_names));
  if (!p.components.empty()) L.strs(k + ".components", p.components);
  if (!p.x.empty()) L.str(k + ".x", p.x);
  if (!p.y.empty()) L.str(k + ".y", p.y);
  L.opt(k + ".x_min", p.x_min);
  L.opt(k + ".x_max", p.x_max);
  L.opt(k + ".y_min", p.y_min);
  L.opt(k + ".y_max", p.y_max);
  L.str(k + ".title", p.title);
  L.flag(k + ".legend", p.legend);
  L.flag(k + ".marker", p.marker);
}

void animation(Lines& L, const std::string& k, const AnimationSpec& a) {
  L.integer(k + ".width", a.width);
  L.integer(k + ".height", a.height);
  L.num(k + ".fps", a.fps);
  L.num(k + ".t_start", a.t_start);
  L.num(k + ".t_end", a.t_end);
  L.integer(k + ".samples", a.samples);
  L.integer(k + ".compression", a.compression);
  L.num(k + ".trail", a.trail);
  L.flag(k + ".triads", a.triads);
  L.flag(k + ".cross", a.cross);
  L.flag(k + ".floor", a.floor);
  L.flag(k + ".shadows", a.shadows);
  L.flag(k + ".labels", a.labels);
  camera(L, k + ".camera", a.camera);
  // Only with a video (without one, frames is true and quality absent), so that the scenes
  // written before these keys keep their fingerprints.
  if (!a.videos.empty()) {
    L.words(k + ".video", a.videos, video_type_names);
    L.flag(k + ".frames", a.png_frames);
    if (a.quality) L.integer(k + ".quality", *a.quality);
  }
  for (std::size_t i = 0; i < a.overlays.size(); ++i) {
    const OverlaySpec& o = a.overlays[i];
    const std::string p = k + ".overlay[" + std::to_string(i) + "]";
    L.word(p + ".kind", name_of(o.kind, overlay_kind_names));
    if (!o.x.empty()) L.str(p + ".x", o.x);
    if (!o.y.empty()) L.str(p + ".y", o.y);
    if (!o.components.empty()) L.strs(p + ".components", o.components);
    L.word(p + ".corner", name_of(o.corner, corner_names));
    if (o.position) L.nums(p + ".position", *o.position);
    L.nums(p + ".size", o.size);
    L.flag(p + ".size_given", o.size_given);
    L.num(p + ".margin", o.margin);
    L.num(p + ".window", o.window);
    L.opt(p + ".dt", o.dt);
    L.opt(p + ".x_min", o.x_min);
    L.opt(p + ".x_max", o.x_max);
    L.opt(p + ".y_min", o.y_min);
    L.opt(p + ".y_max", o.y_max);
    L.flag(p + ".wrap", o.wrap);
    L.str(p + ".title", o.title);
    L.num(p + ".opacity", o.opacity);
    L.num(p + ".font_size", o.font_size);
  }
}

void figure(Lines& L, const std::string& k, const FigureSpec& f) {
  const FigureStyle& s = f.style;
  L.integer(k + ".width", s.width);
  L.integer(k + ".height", s.height);
  L.num(k + ".dpi", s.dpi);
  if (s.title) L.str(k + ".title", *s.title);
  L.word(k + ".font", name_of(s.font, font_names));
  L.num(k + ".font_size", s.font_size);
  L.num(k + ".label_size", s.label_size);
  L.num(k + ".title_size", s.title_size);
  L.num(k + ".line_width", s.line_width);
  L.opt(k + ".point_size", s.point_size);
  if (s.color) L.color(k + ".color", *s.color);
  L.flag(k + ".grid", s.grid);
  L.flag(k + ".wrap_all", s.wrap_all);
  if (!s.wrap.empty()) L.strs(k + ".wrap", s.wrap);
  // Only when not the default PNG alone, so that older scenes keep their fingerprints.
  if (s.formats != std::vector<FigureFormat>{FigureFormat::png}) L.words(k + ".format", s.formats, figure_format_names);
  for (std::size_t i = 0; i < f.panels.size(); ++i) panel(L, k + ".panel[" + std::to_string(i) + "]", f.panels[i]);
  L.integer(k + ".columns", f.columns);
  L.word(k + ".share", name_of(f.share, share_names));
  if (!f.label.empty()) L.str(k + ".label", f.label);
  if (!f.x_label.empty()) L.str(k + ".x_label", f.x_label);
  L.word(k + ".x", name_of(f.work_axis, work_axis_names));
  // The keys below are written only when given, so that older scenes keep their fingerprints.
  if (const auto& i = f.panel_indicator) {
    L.word(k + ".indicator", name_of(i->indicator, indicator_names));
    L.integer(k + ".indicator_periods", i->periods);
    L.integer(k + ".indicator_transient", i->transient);
    L.opt(k + ".indicator_threshold", i->threshold);
  }
  if (!f.y_label.empty()) L.str(k + ".y_label", f.y_label);
  if (!f.from.empty()) L.str(k + ".from", f.from);
  for (std::size_t i = 0; i < f.markers.size(); ++i) L.nums(k + ".markers[" + std::to_string(i) + "]", f.markers[i]);
  L.opt(k + ".color_min", f.color_min);
  L.opt(k + ".color_max", f.color_max);
  const BasinFigureSpec& b = f.basins;
  auto opt_int = [&](const char* key, const std::optional<std::int64_t>& v) {
    if (v) L.integer(k + "." + key, *v);
  };
  opt_int("transient", b.transient);
  opt_int("periods", b.periods);
  opt_int("window", b.window);
  opt_int("indicator_periods", b.indicator_periods);
  opt_int("max_period", b.max_period);
  opt_int("cycles", b.cycles);
  L.opt(k + ".tol", b.tol);
  L.opt(k + ".match_tol", b.match_tol);
  if (b.movie) {
    L.str(k + ".movie.key", b.movie->key);
    L.nums(k + ".movie.values", b.movie->values);
    L.num(k + ".fps", b.fps);
    if (!b.videos.empty()) L.words(k + ".video", b.videos, video_type_names);
    L.flag(k + ".frames", b.png_frames);
    if (b.quality) L.integer(k + ".quality", *b.quality);
  }
}

}  // namespace

std::vector<std::string> canonical_lines(const SceneSpec& s) {
  Lines L;
  L.str("scene.name", s.name);
  L.str("scene.description", s.description);
  const ModelSpec& m = s.model;
  L.word("model.kinematics", name_of(m.kinematics, kinematics_names));
  L.num("model.gravity", m.gravity);
  L.num("model.omega", m.omega);
  L.num("model.psi0", m.psi0);
  L.word("model.dynamics", name_of(m.dynamics, dynamics_names));
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    const LinkSpec& l = m.links[i];
    const std::string k = "model.link[" + std::to_string(i) + "]";
    L.num(k + ".mass", l.mass);
    L.num(k + ".length", l.length);
    L.num(k + ".com", l.com);
    L.nums(k + ".inertia", l.inertia);
    L.flag(k + ".inertia_from_cylinder", l.inertia_from_cylinder);
    L.flag(k + ".point_mass", l.point_mass);
    L.num(k + ".stiffness", l.stiffness);
    L.num(k + ".damping", l.damping);
    L.num(k + ".radius", l.radius);
  }
  L.nums("initial.phi", s.initial.phi);
  L.nums("initial.theta", s.initial.theta);
  L.nums("initial.dphi", s.initial.dphi);
  L.nums("initial.dtheta", s.initial.dtheta);
  const IntegratorSpec& in = s.integrator;
  L.word("integrator.method", name_of(in.method, method_names));
  L.num("integrator.rtol", in.rtol);
  L.num("integrator.atol", in.atol);
  L.num("integrator.dt", in.dt);
  L.num("integrator.dt_min", in.dt_min);
  L.integer("integrator.max_steps", in.max_steps);
  L.num("simulation.t_end", s.simulation.t_end);
  L.num("simulation.sample_dt", s.simulation.sample_dt);
  if (const auto& p = s.poincare) {
    L.word("poincare.kind", name_of(p->kind, map_kind_names));
    L.integer("poincare.periods", p->periods);
    L.integer("poincare.transient", p->transient);
    L.num("poincare.phase", p->phase);
    if (p->kind == MapKind::section) {
      L.str("poincare.section", p->section);
      L.num("poincare.value", p->value);
      L.word("poincare.direction", name_of(p->direction, direction_names));
    }
  }
  if (const auto& w = s.sweep) {
    L.str("sweep.key", w->key);
    L.nums("sweep.values", w->values);
  }
  if (const auto& c = s.scan) {
    L.word("scan.indicator", name_of(c->indicator, indicator_names));
    L.integer("scan.periods", c->periods);
    L.integer("scan.transient", c->transient);
    if (c->threshold) L.num("scan.threshold", *c->threshold);
    L.str("scan.x.key", c->x.key);
    L.nums("scan.x.values", c->x.values);
    L.str("scan.y.key", c->y.key);
    L.nums("scan.y.values", c->y.values);
  }
  camera(L, "camera", s.camera);
  for (std::size_t i = 0; i < s.outputs.size(); ++i) {
    const OutputSpec& o = s.outputs[i];
    const std::string k = "output[" + std::to_string(i) + "]";
    L.str(k + ".name", o.name);
    L.str(k + ".kind", o.kind_name);
    if (o.kind == OutputKind::animation) animation(L, k, o.animation);
    else figure(L, k, o.figure);
  }
  return L.out;
}

bool decides_scan(std::string_view line) {
  for (std::string_view prefix : {"model.", "initial.", "integrator.", "scan."})
    if (line.starts_with(prefix)) return true;
  return false;
}

std::vector<std::string> scan_lines(const SceneSpec& scene) {
  std::vector<std::string> lines = canonical_lines(scene);
  std::erase_if(lines, [](const std::string& l) { return !decides_scan(l); });
  return lines;
}

std::string fingerprint(const std::vector<std::string>& lines) {
  io::Sha256 h;
  for (const auto& l : lines) {
    h.update(l.data(), l.size());
    h.update("\n", 1);
  }
  const auto d = h.digest();
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (auto b : d) out += hex[b >> 4], out += hex[b & 15];
  return out;
}

io::Provenance scene_provenance(const SceneSpec& scene) {
  io::Provenance p;
  p.version = io::version();
  p.scene = scene.file.string();
  p.resolved = canonical_lines(scene);
  p.fingerprint = fingerprint(p.resolved);
  return p;
}

}  // namespace cardan
