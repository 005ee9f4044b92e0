// Scene text -> spec: plain structs that describe one scene completely, with defaults and units.
//
// The loader (scene.hpp) fills every field from TOML and validates every key once, with file,
// line and key in its errors; nothing downstream reads TOML. Enumerated values are enums; their
// names (what a scene writes) are in the *_names tables below, indexed by the enum, so that the
// loader, the canonical form (canonical.hpp) and the messages share one list.
//
// docs/scenes.md documents every key.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/color.hpp"

namespace cardan {

// The name of enum value `e` in its names table.
template <class E, std::size_t N>
constexpr std::string_view name_of(E e, const std::array<std::string_view, N>& names) {
  return names[static_cast<std::size_t>(e)];
}

enum class Kinematics { gimbal, hooke };
inline constexpr std::array<std::string_view, 2> kinematics_names{"gimbal", "hooke"};

enum class DynamicsForm { automatic, general, closed_form };
inline constexpr std::array<std::string_view, 3> dynamics_names{"auto", "general", "closed_form"};

// The integrators (src/integrate/methods.hpp implements each, in this order).
enum class Method {
  automatic, rk4, adams_bashforth_moulton, dopri5, cash_karp54, fehlberg78, bulirsch_stoer,
  rosenbrock4, verner65, verner87, verner98, dop853
};
inline constexpr std::array<std::string_view, 12> method_names{
    "auto",       "rk4",         "adams_bashforth_moulton", "dopri5",   "cash_karp54", "fehlberg78",
    "bulirsch_stoer", "rosenbrock4", "verner65",           "verner87", "verner98",    "dop853"};

struct LinkSpec {
  double mass = 1.0;                            // kg
  double length = 1.0;                          // L: this joint to the next joint, m
  double com = 0.5;                             // e: this joint to the centre of mass, m
  std::array<double, 3> inertia{0.0, 0.0, 0.0}; // I1, I2, I3 about the centre of mass, link frame
                                                // (axis 3 along the link), kg m^2
  bool inertia_from_cylinder = false;           // inertia = "cylinder": from mass, radius, length
  double stiffness = 0.0;                       // k of the joint above this link, N m/rad
  double damping = 0.0;                         // c of the joint above this link, N m s/rad
  double radius = 0.05;                         // m; drawing, and inertia = "cylinder"
  bool point_mass = false;                      // no rotational kinetic energy: inertia 0 (the paper's
                                                // double-link simplification of link 2)
};

// Solid cylinder of mass m, radius r and length L about its centre, axis 3 along the link:
// I1 = I2 = m (3 r^2 + L^2) / 12, I3 = m r^2 / 2.
std::array<double, 3> cylinder_inertia(double mass, double radius, double length);

struct ModelSpec {
  Kinematics kinematics = Kinematics::gimbal;
  double gravity = 9.81;                        // m/s^2, along -X3
  double omega = 0.0;                           // drive speed of the first shaft, rad/s
  double psi0 = 0.0;                            // drive angle at t = 0, rad
  DynamicsForm dynamics = DynamicsForm::automatic;
  std::vector<LinkSpec> links;                  // top to bottom, 1 .. 8
};
inline constexpr std::size_t max_links = 8;     // the dynamics keep 16 x 16 matrices on the stack

struct InitialSpec {                            // one entry per link
  std::vector<double> phi, theta;               // rad
  std::vector<double> dphi, dtheta;             // rad/s
};

struct IntegratorSpec {
  Method method = Method::automatic;            // auto: verner87, or rosenbrock4 for stiff joints
  double rtol = 1e-10;
  double atol = 1e-10;
  double dt = 1e-3;                             // s: fixed step (rk4), first trial step otherwise
  double dt_min = 1e-12;                        // s: smaller accepted steps stop the run
  std::int64_t max_steps = 100'000'000;         // step budget for one run
};

struct SimulationSpec {
  double t_end = 10.0;                          // s
  double sample_dt = 0.1;                       // spacing of trajectory samples, s
};

enum class MapKind { strobe, section };
inline constexpr std::array<std::string_view, 2> map_kind_names{"strobe", "section"};
enum class Direction { up, down, both };
inline constexpr std::array<std::string_view, 3> direction_names{"up", "down", "both"};

struct PoincareSpec {
  MapKind kind = MapKind::strobe;
  std::int64_t periods = 1000;                  // drive periods T = 2 pi / |omega| to integrate
  std::int64_t transient = 0;                   // leading periods dropped
  double phase = 0.0;                           // t0 = phase * T
  std::string section;                          // state column that crosses (kind = section)
  double value = 0.0;                           // section value
  Direction direction = Direction::up;
};

struct SweepSpec {
  std::string key;                              // scene key path, [*] allowed: model.link[*].stiffness
  std::vector<double> values;
};

// [scan]: a chaos indicator over a plane of two scene keys (docs/scenes.md).
enum class Indicator { megno, lyapunov };
inline constexpr std::array<std::string_view, 2> indicator_names{"megno", "lyapunov"};

struct ScanAxis {
  std::string key;                              // a key sweeps can set (scene/parameters.hpp)
  std::vector<double> values;
};

// A chaos indicator as a figure asks for it (a sheet's {verdict} labels); the [scan] has its own.
struct IndicatorSettings {
  Indicator indicator = Indicator::megno;
  std::int64_t periods = 200;                   // drive periods the indicator runs over
  std::int64_t transient = 0;                   // periods before it starts counting
  std::optional<double> threshold;              // of the verdict; default per indicator (chaos/indicator.hpp)
};

struct ScanSpec {
  Indicator indicator = Indicator::megno;
  std::int64_t periods = 200;                   // drive periods per cell
  std::int64_t transient = 0;                   // periods before the indicator starts counting
  ScanAxis x, y;                                // cell (ix, iy) sets x.values[ix] and y.values[iy]
  std::optional<double> threshold;              // the verdict's: <Y> (megno) or 1/s (lyapunov); default per indicator
  std::size_t cells() const { return x.values.size() * y.values.size(); }
  IndicatorSettings settings() const { return {indicator, periods, transient, threshold}; }
};

// ---- outputs ------------------------------------------------------------------------------

enum class Framing { run, reach, fixed };
inline constexpr std::array<std::string_view, 3> framing_names{"run", "reach", "fixed"};

// [camera], or an output's own [output.camera].
struct CameraSpec {
  Framing framing = Framing::run;               // run: fit the chain's extent over the frames
  std::optional<std::array<double, 3>> position;// m; with run/reach only its direction counts
  std::array<double, 3> target{0, 0, 0};        // m; fixed only
  double azimuth_deg = -60;                     // view direction when no position: from +X to +Y
  double elevation_deg = 18;                    // and up from the horizontal
  std::array<double, 3> up{0, 0, 1};
  double fov_deg = 35;                          // vertical field of view
  double margin = 1.04;                         // >= 1: room around the fitted extent
};

enum class Corner { upper_left, upper_right, lower_left, lower_right };
inline constexpr std::array<std::string_view, 4> corner_names{"upper_left", "upper_right", "lower_left",
                                                              "lower_right"};

enum class OverlayKind { phase, poincare, timeseries, text };
inline constexpr std::array<std::string_view, 4> overlay_kind_names{"phase", "poincare", "timeseries", "text"};

// An [[output.overlay]] inset panel drawn into each frame of an animation.
struct OverlaySpec {
  OverlayKind kind = OverlayKind::phase;
  std::string x, y;                             // phase, poincare: state columns
  std::vector<std::string> components;          // timeseries
  Corner corner = Corner::upper_right;
  std::optional<std::array<double, 2>> position;// top-left corner, fractions of the frame
  std::array<double, 2> size{0.3, 0.3};         // fractions of the frame's width, height
  bool size_given = false;                      // text: height from the font unless given
  double margin = 0.015;                        // fraction of the frame's height
  double window = 0;                            // s of history (phase, timeseries); 0: all
  std::optional<double> dt;                     // s between trace samples
  std::optional<double> x_min, x_max, y_min, y_max;
  bool wrap = false;                            // angles wrapped to (-pi, pi]
  std::string title;                            // markup above the plot (not text)
  double opacity = 0.85;                        // of the panel's white background
  double font_size = 7;                         // pt
};

// The video files an animation can write (src/video: H.264, VP9, GIF).
enum class VideoType { mp4, webm, gif };
inline constexpr std::array<std::string_view, 3> video_type_names{"mp4", "webm", "gif"};

struct AnimationSpec {
  int width = 1280, height = 720;               // px
  double fps = 30;                              // frames per second of scene time
  double t_start = 0, t_end = 10;               // s
  int samples = 4;                              // multisampling
  int compression = 1;                          // PNG compression level, 0..9
  double trail = 1.5;                           // s of fading trail behind each link end
  bool triads = true, cross = true, floor = true, shadows = true, labels = true;
  CameraSpec camera;                            // the output's own, else the scene's [camera]
  std::vector<OverlaySpec> overlays;
  std::vector<VideoType> videos;                // video = "mp4" or a list: out/<scene>/<name>.<ext> each
  bool png_frames = true;                       // frames: the PNG sequence (default: true without video)
  std::optional<int> quality;                   // the videos' CRF (mp4 0..51, webm 0..63); none: theirs
  // The number of frames: floor((t_end - t_start) fps) + 1 (t_end is the last when on the grid).
  std::int64_t frames() const;
  // The time of frame i: t_start + i / fps.
  double frame_time(std::int64_t i) const { return t_start + static_cast<double>(i) / fps; }
};

enum class FigureKind { timeseries, phase, poincare, sheet, orbit, figure, workprecision, scanmap, basins };
inline constexpr std::array<std::string_view, 9> figure_kind_names{
    "timeseries", "phase", "poincare", "sheet", "orbit", "figure", "workprecision", "scanmap", "basins"};

enum class FontName { sans, serif, mono };
inline constexpr std::array<std::string_view, 3> font_names{"sans", "serif", "mono"};

enum class ShareLimits { all, none, row, column };
inline constexpr std::array<std::string_view, 4> share_names{"all", "none", "row", "column"};

enum class WorkAxis { both, seconds, evaluations };
inline constexpr std::array<std::string_view, 3> work_axis_names{"both", "seconds", "evaluations"};

// The files a figure can be written as: PNG (GL), PDF and SVG (cairo).
enum class FigureFormat { png, pdf, svg };
inline constexpr std::array<std::string_view, 3> figure_format_names{"png", "pdf", "svg"};

// Style keys of a figure (the top-level [figure] table sets them for every figure).
struct FigureStyle {
  int width = 1800, height = 1200;              // px
  double dpi = 300;
  std::optional<std::string> title;             // markup, scene fields filled in
  FontName font = FontName::sans;
  double font_size = 8, label_size = 9, title_size = 10;   // pt
  double line_width = 0.8;                      // pt
  std::optional<double> point_size;             // pt (default per kind)
  std::optional<Color> color;                   // series colour when one series
  bool grid = false;
  bool wrap_all = false;                        // every angle column wrapped to (-pi, pi]
  std::vector<std::string> wrap;                // or these columns
  std::vector<FigureFormat> formats{FigureFormat::png};   // format = "png", "pdf", "svg" or a list:
                                                // out/<scene>/<name>.<ext> each
};

enum class PanelKind { timeseries, phase, poincare };
inline constexpr std::array<std::string_view, 3> panel_kind_names{"timeseries", "phase", "poincare"};

// One panel of a figure: a time history, a phase plot or a Poincare map of one run.
struct PanelSpec {
  PanelKind kind = PanelKind::timeseries;
  std::vector<std::string> components;          // timeseries
  std::string x, y;                             // phase, poincare
  std::optional<double> x_min, x_max, y_min, y_max;   // timeseries: x is t (t_min, t_max)
  std::string title;
  bool legend = true;                           // timeseries
  bool marker = false;                          // phase: a dot at the last point
};

// A basins figure (docs/basins.md): the attractor each start of the [scan] plane reaches. The
// settling keys are `cardan attractors`'s options (unset: its defaults); `movie` steps a third
// key over the frames of a movie, one basin figure per value.
struct BasinFigureSpec {
  std::optional<std::int64_t> transient, periods, window, indicator_periods;
  std::optional<std::int64_t> max_period, cycles;
  std::optional<double> tol, match_tol;
  std::optional<ScanAxis> movie;                // key and values: one frame each
  double fps = 2;                               // movie frames per second
  std::vector<VideoType> videos;                // video = "mp4", ...: out/<scene>/<name>.<ext>
  bool png_frames = true;                       // frames: out/<scene>/<name>/frame_*.png
  std::optional<int> quality;                   // the videos' CRF
};

struct FigureSpec {
  FigureKind kind = FigureKind::timeseries;
  FigureStyle style;
  std::vector<PanelSpec> panels;                // one (or the sheet's template, orbit's y); figure: several
  int columns = 0;                              // sheet, figure: grid columns (0: automatic)
  ShareLimits share = ShareLimits::all;         // sheet
  std::string label;                            // sheet: corner label; {} or {value} is the sweep value,
                                                // {verdict} and {indicator} the panel's chaos indicator
  std::optional<IndicatorSettings> panel_indicator;   // sheet: when the label names {verdict} or {indicator}
  std::string x_label;                          // orbit, scanmap
  std::string y_label;                          // scanmap
  WorkAxis work_axis = WorkAxis::both;          // workprecision
  std::string from;                             // scanmap: a scan CSV to draw ("": the scan is computed)
  std::vector<std::array<double, 2>> markers;   // scanmap: (x, y) points to mark, in the [scan] axes' units
  std::optional<double> color_min, color_max;   // scanmap: the colour bar's range (default: the cells' and the threshold)
  BasinFigureSpec basins;                       // basins
};

enum class OutputKind { animation, figure };

// An [[output]] entry: an animation or a figure, with every key read.
struct OutputSpec {
  std::string name;                             // file or folder name under out/<scene>/
  std::string kind_name;                        // as written: "animation", "sheet", ...
  OutputKind kind = OutputKind::animation;
  AnimationSpec animation;                      // kind == animation
  FigureSpec figure;                            // kind == figure
  std::string key;                              // "output[i]", the key path of the entry
  std::string where;                            // "file:line" of the entry, for messages
};

struct SceneSpec {
  std::filesystem::path file;                   // where it came from ("<string>" for inline scenes)
  std::string name;                             // file stem unless [scene] name = "..."
  std::string description;                      // [scene] description, may be empty
  std::vector<std::string> overrides;           // the --set KEY=VALUE arguments applied, in order
  ModelSpec model;
  InitialSpec initial;
  IntegratorSpec integrator;
  SimulationSpec simulation;
  std::optional<PoincareSpec> poincare;
  std::optional<SweepSpec> sweep;
  std::optional<ScanSpec> scan;
  CameraSpec camera;                            // [camera]
  std::vector<OutputSpec> outputs;
  std::vector<std::string> warnings;            // non-fatal findings, one line each

  // The output called `name`, or nullptr.
  const OutputSpec* output(std::string_view name) const;
};

// State column names for n links: phi1, theta1, ..., phiN, thetaN, dphi1, dtheta1, ..., dthetaN
// (the order of the state vector and of every CSV).
std::vector<std::string> state_columns(std::size_t links);

// The index of a state column in the state vector (state_columns order), or -1.
int state_column_index(std::string_view name, std::size_t links);

// Whether a state column is an angle (phi*, theta*) rather than a rate.
bool is_angle_column(std::string_view name);

// The drive period T = 2 pi / |omega|, s; throws std::invalid_argument when omega is 0.
double drive_period(double omega);

}  // namespace cardan
