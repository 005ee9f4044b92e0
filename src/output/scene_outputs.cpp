#include "output/scene_outputs.hpp"

#include <charconv>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>

#include "io/format.hpp"
#include "basins/shard_file.hpp"
#include "output/basin_data.hpp"
#include "output/figure_file.hpp"
#include "output/frame_fan_out.hpp"
#include "output/png_sequence.hpp"
#include "output/scan_csv.hpp"
#include "output/video_sink.hpp"
#include "plot/figure_output.hpp"
#include "plot/gl_plot.hpp"
#include "plot/overlay.hpp"
#include "runs/runs.hpp"
#include "runs/scan.hpp"
#include "scene/canonical.hpp"
#include "scene/parameters.hpp"
#include "scene/scene.hpp"

namespace cardan::output {

namespace {

video::VideoFormat video_format(VideoType type) {
  switch (type) {
    case VideoType::mp4: return video::VideoFormat::mp4;
    case VideoType::webm: return video::VideoFormat::webm;
    case VideoType::gif: return video::VideoFormat::gif;
  }
  return video::VideoFormat::mp4;
}

// "12.3 KiB", "1.2 MiB": a file's size for the log.
std::string size_text(const std::filesystem::path& file) {
  std::error_code ec;
  const double bytes = static_cast<double>(std::filesystem::file_size(file, ec));
  char s[32];
  if (bytes < 1024.0 * 1024.0) std::snprintf(s, sizeof s, "%.1f KiB", bytes / 1024.0);
  else std::snprintf(s, sizeof s, "%.1f MiB", bytes / (1024.0 * 1024.0));
  return s;
}

bool selected(const OutputSpec& o, const SceneRenderOptions& options) {
  if (!options.only.empty() && o.name != options.only) return false;
  if (options.figures_only && o.kind != OutputKind::figure) return false;
  // workprecision figures are drawn by `cardan bench`, which measures the methods.
  return !(o.kind == OutputKind::figure && o.figure.kind == FigureKind::workprecision && options.only.empty());
}

// The cells of a scan as a scanmap draws them.
plot::ScanData scan_data(const SceneSpec& scene, const std::vector<runs::ScanCell>& cells, double threshold) {
  const ScanSpec& scan = *scene.scan;
  plot::ScanData d;
  d.x_key = scan.x.key;
  d.y_key = scan.y.key;
  d.x_values = scan.x.values;
  d.y_values = scan.y.values;
  for (const runs::ScanCell& c : cells) {
    d.values.push_back(c.value);
    d.chaotic.push_back(c.chaotic);
  }
  d.indicator = scan.indicator;
  d.threshold = threshold;
  d.periods = scan.periods;
  return d;
}

// The attractors of a scene's plane of starts as its basins output `o` asks for them, computed or
// read from `file` (`cardan attractors`'s JSON, checked against the scene); errors name the output.
basins::BasinResult scene_basins(const SceneSpec& spec, const OutputSpec& o, const SceneRenderOptions& options,
                                 const std::filesystem::path& file = {}) {
  const basins::BasinSettings settings = basin_settings(o.figure.basins);
  if (!file.empty()) return basins::read_attractors(file, spec, settings);
  try {
    basins::check_basin_scene(spec);
    basins::check_settings(settings.settle);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(o.where + ": " + o.key + ": " + e.what());
  }
  basins::BasinOptions bo;
  bo.threads = options.sweep_threads;
  return basins::find_attractors(spec, settings, bo);
}

// The `cardan attractors` options of a basins output's settling keys (those it sets).
std::string settling_options(const BasinFigureSpec& b) {
  std::string o;
  auto add = [&](const char* option, const std::string& value) { o += std::string(" ") + option + " " + value; };
  if (b.transient) add("--transient", std::to_string(*b.transient));
  if (b.periods) add("--periods", std::to_string(*b.periods));
  if (b.max_period) add("--max-period", std::to_string(*b.max_period));
  if (b.cycles) add("--cycles", std::to_string(*b.cycles));
  if (b.tol) add("--tol", format_double(*b.tol));
  if (b.window) add("--window", std::to_string(*b.window));
  if (b.indicator_periods) add("--indicator-periods", std::to_string(*b.indicator_periods));
  if (b.match_tol) add("--match-tol", format_double(*b.match_tol));
  return o;
}

// A settling check's message with the scene's key names instead of the command's options.
std::string scene_keys(std::string m) {
  for (const auto& [option, key] : {std::pair{"--indicator-periods", "indicator_periods"}, std::pair{"--max-period", "max_period"},
                                    std::pair{"max-period", "max_period"}, std::pair{"--match-tol", "match_tol"},
                                    std::pair{"--transient", "transient"}, std::pair{"--periods", "periods"},
                                    std::pair{"--cycles", "cycles"}, std::pair{"--window", "window"}, std::pair{"--tol", "tol"}})
    for (std::size_t at = m.find(option); at != std::string::npos; at = m.find(option, at + std::strlen(key)))
      m.replace(at, std::strlen(option), key);
  return m;
}

// The file a basins movie drawn `from` a folder reads for frame i.
std::filesystem::path frame_file(const OutputSpec& o, std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06zu.json", i);
  return std::filesystem::path(o.figure.from) / name;
}

// A basins movie: the output's basins figure for each value of its movie key, frame by frame
// into its videos and PNG frames (`resume` does not apply: a frame's colours follow the frames
// before it, so every frame is computed again).
void render_basin_movie(const SceneSpec& spec, const OutputSpec& o, const std::filesystem::path& base,
                        const io::Provenance& p, plot::GlPlotter& plotter, const SceneRenderOptions& options,
                        SceneRender& result) {
  const BasinFigureSpec& b = o.figure.basins;
  const ScanAxis& movie = *b.movie;
  const std::vector<Parameter> key{Parameter::resolve(spec, movie.key)};

  const int width = o.figure.style.width, height = o.figure.style.height;
  const std::size_t count = movie.values.size();
  std::vector<std::unique_ptr<VideoSink>> videos;
  if (!options.png_only)
    for (VideoType type : b.videos) {
      VideoSinkOptions vo;
      vo.format = video_format(type);
      vo.quality = b.quality.value_or(-1);
      videos.push_back(std::make_unique<VideoSink>(base / (o.name + "." + std::string(name_of(type, video_type_names))),
                                                   width, height, b.fps, p, spec.name + "/" + o.name, vo));
    }
  std::optional<PngSequence> frames;
  const std::filesystem::path dir = base / o.name;
  if (b.png_frames) {
    std::vector<double> times;
    for (std::size_t i = 0; i < count; ++i) times.push_back(static_cast<double>(i) / b.fps);
    PngSequenceOptions so;
    so.threads = options.threads;
    frames.emplace(dir, width, height, static_cast<std::int64_t>(count), p, times, so);
  }
  std::vector<render::FrameSink*> sinks;
  for (const auto& v : videos) sinks.push_back(v.get());
  if (frames) sinks.push_back(&*frames);
  if (sinks.empty()) {
    result.skipped.push_back(o.name + ": a basins movie with frames = false (video only)");
    return;
  }
  std::optional<FrameFanOut> fan;
  if (sinks.size() > 1) fan.emplace(sinks);
  render::FrameSink& sink = fan ? static_cast<render::FrameSink&>(*fan) : *sinks.front();
  const KeyLabel label = key_label(movie.key);
  SlotTracker slots(0.5);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < count; ++i) {
    const double value = movie.values[i];
    if (options.progress)
      std::fprintf(stderr, "\rcardan: %s/%s: frame %zu/%zu (%s = %s)   ", spec.name.c_str(), o.name.c_str(), i + 1, count,
                   movie.key.c_str(), format_number(value).c_str());
    const SceneSpec at = with_parameters(spec, key, {value});
    basins::BasinResult r;
    try {
      r = scene_basins(at, o, options, o.figure.from.empty() ? std::filesystem::path() : frame_file(o, i));
    } catch (const std::exception& e) {
      if (options.progress) std::fprintf(stderr, "\n");
      throw std::runtime_error(o.name + ": frame " + std::to_string(i) + " (" + movie.key + " = " + format_number(value) +
                               "): " + e.what());
    }
    plot::FigureData data;
    data.basins = basin_data(at, r, slots.next(r, basins::StateMetric(Model::compile(at.model))));
    if (movie.key != "model.omega")
      data.basins.title += ", " + label.symbol + " = " + format_number(label.scale * value) + (label.unit.empty() ? "" : " " + label.unit);
    const plot::Figure figure = plot::build_figure(at, o, data);
    plot::FontCache fonts;
    const plot::FigureLayout layout = plot::layout_figure(figure, fonts);
    const image::Rgba8 im = plotter.draw(layout.draw);
    image::Rgba8* buffer = sink.acquire();
    // The sinks take frames bottom row first, as the renderer reads them back.
    const std::size_t row = static_cast<std::size_t>(width) * 4;
    for (int y = 0; y < height; ++y)
      std::copy_n(im.pixels.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(height - 1 - y)), row,
                  buffer->pixels.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)));
    sink.submit(static_cast<std::int64_t>(i), buffer);
  }
  if (options.progress) std::fprintf(stderr, "\n");
  sink.finish();
  std::string where;
  if (frames) {
    const auto files = frames->files();
    result.files.insert(result.files.end(), files.begin(), files.end());
    where = dir.string();
  }
  for (const auto& v : videos) {
    result.others.push_back(v->path());
    where += (where.empty() ? "" : ", ") + v->summary();
  }
  if (!options.quiet)
    std::fprintf(stderr, "cardan: %s/%s: %zu basin frames %dx%d over %s -> %s (%.1f s)\n", spec.name.c_str(), o.name.c_str(),
                 count, width, height, movie.key.c_str(), where.c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

// Every basins output among `outputs` checked before anything is drawn: its settling keys, each
// movie frame's scene (a drive), and the files it is drawn `from` (there, and of this plane and
// these settings), so that a bad frame does not stop a movie half-way.
void check_basin_outputs(const SceneSpec& spec, const std::vector<const OutputSpec*>& outputs) {
  for (const OutputSpec* o : outputs) {
    if (o->kind != OutputKind::figure || o->figure.kind != FigureKind::basins) continue;
    const basins::BasinSettings settings = basin_settings(o->figure.basins);
    try {
      basins::check_settings(settings.settle);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(o->where + ": " + o->key + ": " + scene_keys(e.what()));
    }
    if (!o->figure.basins.movie) {
      if (!o->figure.from.empty()) basins::read_attractors(o->figure.from, spec, settings);
      continue;
    }
    const ScanAxis& movie = *o->figure.basins.movie;
    const std::vector<Parameter> key{Parameter::resolve(spec, movie.key)};
    for (std::size_t i = 0; i < movie.values.size(); ++i) {
      const SceneSpec at = with_parameters(spec, key, {movie.values[i]});
      const std::string frame = o->name + ": frame " + std::to_string(i) + " (" + movie.key + " = " + format_number(movie.values[i]) + ")";
      try {
        basins::check_basin_scene(at);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(frame + ": " + e.what());
      }
      if (o->figure.from.empty()) continue;
      const std::filesystem::path file = frame_file(*o, i);
      if (!std::filesystem::exists(file)) {
        char value[32];
        const auto end = std::to_chars(value, value + sizeof value, movie.values[i]).ptr;  // the shortest text that reads back exactly
        throw std::runtime_error(frame + ": " + file.string() + " is missing: make it with `cardan attractors " +
                                 shell_quote(spec.file.string()) + " --set " + shell_quote(movie.key + "=" + std::string(value, end)) +
                                 settling_options(o->figure.basins) + " --json " + shell_quote(file.string()) +
                                 "` (with the scene's other --set values)");
      }
      basins::read_attractors(file, at, settings);
    }
  }
}

// What the chosen figures need of the chaos indicator, computed (or read) once: the scene's
// scan (for scanmaps without `from`), and each sheet's panel indicators.
class Indicators {
 public:
  Indicators(const SceneSpec& spec, const SceneRenderOptions& options) : spec_(spec), options_(options) {}

  // Reads (and checks against the scene's [scan]) the scan file of every scanmap among
  // `outputs` that has one, so that a stale file stops the render before anything is drawn.
  void read_files(const std::vector<const OutputSpec*>& outputs) {
    for (const OutputSpec* o : outputs)
      if (o->kind == OutputKind::figure && o->figure.kind == FigureKind::scanmap && !o->figure.from.empty() &&
          !files_.count(o->figure.from)) {
        const ScanFile f = read_scene_scan(spec_, o->figure.from);
        files_.emplace(o->figure.from, scan_data(spec_, f.cells, f.threshold));
      }
  }

  // The scan a scanmap draws: its `from` file (read_files), else the scene's scan, computed on
  // the first call.
  plot::ScanData scan(const OutputSpec& o) {
    if (!o.figure.from.empty()) return files_.at(o.figure.from);
    if (!computed_) {
      const auto start = std::chrono::steady_clock::now();
      runs::ScanOptions so;
      so.threads = options_.sweep_threads;
      computed_ = scan_data(spec_, runs::run_scan(spec_, so), runs::verdict_threshold(spec_.scan->settings()));
      integrations_ += static_cast<int>(computed_->values.size());
      if (!options_.quiet)
        std::fprintf(stderr, "cardan: %s: scan of %zu cells (%.2f s)\n", spec_.name.c_str(), computed_->values.size(),
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return *computed_;
  }

  // The indicator of each sweep value, for a sheet whose label names {verdict} or {indicator}.
  void label_sheet(const OutputSpec& o, plot::FigureData& data) {
    std::function<void(double)> progress;
    if (options_.progress)
      progress = [&](double f) { std::fprintf(stderr, "\rcardan: %s/%s: labels %5.1f%%", spec_.name.c_str(), o.name.c_str(), 100 * f); };
    std::vector<chaos::IndicatorValue> v;
    try {
      v = runs::sweep_indicators(spec_, *o.figure.panel_indicator, options_.sweep_threads, progress);
    } catch (...) {
      if (options_.progress) std::fprintf(stderr, "\n");
      throw;
    }
    if (options_.progress) std::fprintf(stderr, "\n");
    integrations_ += static_cast<int>(v.size());
    for (std::size_t i = 0; i < data.sweep.size() && i < v.size(); ++i) data.sweep[i].indicator = plot::Verdict{v[i].value, v[i].chaotic};
  }

  // The runs of the variational system so far (one per labelled sweep value or computed cell).
  int integrations() const { return integrations_; }

 private:
  const SceneSpec& spec_;
  const SceneRenderOptions& options_;
  std::optional<plot::ScanData> computed_;
  std::map<std::string, plot::ScanData> files_;   // by `from`
  int integrations_ = 0;                           // of the variational system, one per value or cell
};

// The grids an animation reads: its frames and its overlay panels' samples.
void declare_animation(const SceneSpec& scene, const OutputSpec& o, runs::RunPlan& plan) {
  plan.want_grid(plan.scene, render::animation_frame_times(o.animation));
  for (runs::Grid& g : plot::AnimationOverlay::grids(scene, o))
    if (!g.empty()) plan.want_grid(plan.scene, std::move(g));
}

}  // namespace

runs::RunPlan scene_run_plan(const SceneSpec& spec) {
  runs::RunPlan plan;
  for (const OutputSpec& o : spec.outputs) {
    if (o.kind == OutputKind::animation) declare_animation(spec, o, plan);
    else if (o.figure.kind != FigureKind::workprecision) plot::declare_figure(spec, o, plan);
  }
  return plan;
}

SceneRender render_scene(const SceneSpec& spec, const std::filesystem::path& out_root, const SceneRenderOptions& options) {
  std::vector<const OutputSpec*> chosen;
  for (const OutputSpec& o : spec.outputs)
    if (selected(o, options)) chosen.push_back(&o);
  if (chosen.empty()) {
    if (!options.only.empty()) {
      const OutputSpec* o = spec.output(options.only);
      if (o && options.figures_only)
        throw std::runtime_error(spec.file.string() + ": output \"" + options.only + "\" is an animation, not a figure");
      std::string names;
      for (const OutputSpec& out : spec.outputs) names += (names.empty() ? "" : ", ") + out.name;
      throw std::runtime_error(spec.file.string() + ": no output named \"" + options.only + "\" (outputs: " +
                               (names.empty() ? "none" : names) + ")");
    }
    throw std::runtime_error(spec.file.string() + (options.figures_only ? ": no figure [[output]] to draw"
                                                                        : ": no [[output]] to render"));
  }

  // A scanmap's scan file is read and checked first: a stale one stops the render before it runs.
  Indicators indicators(spec, options);
  indicators.read_files(chosen);
  check_basin_outputs(spec, chosen);

  // One plan from every output of the scene (not only the chosen), so --only changes no bytes.
  runs::RunPlan plan = scene_run_plan(spec);
  for (const OutputSpec* o : chosen)
    if (o->kind == OutputKind::figure && o->figure.kind == FigureKind::workprecision) plot::declare_figure(spec, *o, plan);

  // The GL context first: its limits decide whether the animations can be drawn at all.
  gl::Context context;
  SceneRender result;
  result.gl = context.info();
  for (const OutputSpec* o : chosen)
    if (o->kind == OutputKind::animation)
      render::check_animation_size(*o, context.info().max_renderbuffer_size, context.info().max_samples, options.threads);

  const runs::SceneRuns scene_runs(spec);
  runs::RunOptions ro;
  ro.threads = options.sweep_threads;
  if (options.progress && spec.sweep && (plan.sweep.map || !plan.sweep.grids.empty()))
    ro.progress = [&](const runs::SweepProgress& p) {
      std::fprintf(stderr, "\rcardan: %s: sweep %5.1f%%, %zu/%zu values done", spec.name.c_str(), 100 * p.fraction, p.done, p.values);
    };
  const runs::Results results = scene_runs.run(plan, ro);
  if (ro.progress) std::fprintf(stderr, "\n");
  result.integrations = results.integrations;
  if (options.verbose) std::fprintf(stderr, "cardan: debug: %s: integrations: %d\n", spec.name.c_str(), results.integrations);
  if (results.scene) results.scene->rethrow();

  const io::Provenance provenance = scene_provenance(spec);
  std::optional<plot::GlPlotter> plotter;
  for (const OutputSpec* o : chosen) {
    io::Provenance p = provenance;
    p.set("output", o->name);
    const std::filesystem::path base = out_root / spec.name;
    if (o->kind == OutputKind::figure && o->figure.kind == FigureKind::basins && o->figure.basins.movie) {
      context.make_current();
      if (!plotter) plotter.emplace();
      render_basin_movie(spec, *o, base, p, *plotter, options, result);
      continue;
    }
    if (o->kind == OutputKind::figure) {
      std::vector<FigureFormat> formats = o->figure.style.formats;
      if (options.png_only) std::erase_if(formats, [](FigureFormat f) { return f != FigureFormat::png; });
      if (formats.empty()) {
        result.skipped.push_back(o->name + ": a figure without \"png\" in its format");
        continue;
      }
      context.make_current();
      std::vector<std::unique_ptr<FigureSink>> sinks;
      for (FigureFormat format : formats) {
        const std::filesystem::path file = base / (o->name + "." + std::string(name_of(format, figure_format_names)));
        if (format == FigureFormat::png) {
          if (!plotter) plotter.emplace();
          sinks.push_back(std::make_unique<PngFigure>(file, *plotter));
        } else {
          const plot::VectorFormat vf = format == FigureFormat::pdf ? plot::VectorFormat::pdf : plot::VectorFormat::svg;
          sinks.push_back(std::make_unique<VectorFigure>(file, vf, spec.name + "/" + o->name));
        }
      }
      std::vector<FigureSink*> raw;
      for (const auto& sink : sinks) raw.push_back(sink.get());
      plot::FigureData data = plot::figure_data(spec, *o, results);
      if (o->figure.kind == FigureKind::scanmap) data.scan = indicators.scan(*o);
      if (o->figure.kind == FigureKind::basins) data.basins = basin_data(spec, scene_basins(spec, *o, options, o->figure.from));
      if (o->figure.kind == FigureKind::sheet && o->figure.panel_indicator) indicators.label_sheet(*o, data);
      const plot::Figure f = plot::build_figure(spec, *o, data);
      write_figure(f, raw, p, [&](const FigureSink& sink, double seconds) {
        (sink.path().extension() == ".png" ? result.files : result.others).push_back(sink.path());
        if (!options.quiet) std::fprintf(stderr, "cardan: %s (%s, %.2f s)\n", sink.path().string().c_str(), size_text(sink.path()).c_str(), seconds);
        if (options.on_figure_file) options.on_figure_file(sink.path(), seconds);
      });
      continue;
    }
    const AnimationSpec& a = o->animation;
    const bool png_frames = a.png_frames;
    if (options.png_only && !png_frames) {
      result.skipped.push_back(o->name + ": an animation with frames = false (video only)");
      continue;
    }
    const runs::Record& record = results.scene_record();
    const std::vector<double> times = render::animation_frame_times(a);
    const std::vector<std::size_t> rows = record.rows(times);
    const render::FrameStates states = [&](std::size_t i) { return record.state(rows[i]); };
    context.make_current();
    const render::AnimationPlan aplan = render::plan_animation(spec, *o, *record.model, states);
    std::unique_ptr<plot::AnimationOverlay> overlay;
    if (!a.overlays.empty()) overlay = std::make_unique<plot::AnimationOverlay>(spec, *o, record);
    context.make_current();
    // The sinks: every video (each takes every frame, so one of them leads a fan-out), then the frames.
    std::vector<std::unique_ptr<VideoSink>> videos;
    if (!options.png_only)
      for (VideoType type : a.videos) {
        VideoSinkOptions vo;
        vo.format = video_format(type);
        vo.quality = a.quality.value_or(-1);
        const std::string ext(name_of(type, video_type_names));
        videos.push_back(std::make_unique<VideoSink>(base / (o->name + "." + ext), a.width, a.height, a.fps, p,
                                                     spec.name + "/" + o->name, vo));
      }
    std::optional<PngSequence> frames;
    const std::filesystem::path dir = base / o->name;
    if (png_frames) {
      PngSequenceOptions so;
      so.threads = options.threads;
      so.compression = a.compression;
      so.resume = options.resume;
      so.force = options.force;
      frames.emplace(dir, a.width, a.height, static_cast<std::int64_t>(times.size()), p, times, so);
    }
    std::vector<render::FrameSink*> sinks;
    for (const auto& v : videos) sinks.push_back(v.get());
    if (frames) sinks.push_back(&*frames);
    std::optional<FrameFanOut> fan;
    if (sinks.size() > 1) fan.emplace(sinks);
    render::FrameSink& sink = fan ? static_cast<render::FrameSink&>(*fan) : *sinks.front();

    render::RenderOptions rop;
    rop.progress = options.progress;
    if (overlay) rop.overlay = [&](std::int64_t frame, double) { overlay->draw(frame); };
    render::AnimationStats s = render::render_animation(aplan, states, sink, rop);
    s.renderer = context.info().renderer + " on " + context.info().backend;
    double encode = 0;
    std::uint64_t bytes = 0;
    std::string where;
    if (frames) {
      const auto files = frames->files();
      result.files.insert(result.files.end(), files.begin(), files.end());
      encode += frames->encode_seconds();
      bytes += frames->bytes();
      where = dir.string();
    }
    for (const auto& v : videos) {
      result.others.push_back(v->path());
      encode += v->encode_seconds();
      bytes += v->bytes();
      where += (where.empty() ? "" : ", ") + v->summary();
    }
    if (!options.quiet) {
      if (options.resume && frames)
        std::fprintf(stderr, "cardan: %s/%s: resumed, %lld complete frame(s) kept%s\n", spec.name.c_str(), o->name.c_str(),
                     static_cast<long long>(frames->kept()), videos.empty() ? "" : " (the video is written whole)");
      const double fps = s.seconds > 0 ? static_cast<double>(s.frames) / s.seconds : 0.0;
      std::fprintf(stderr, "cardan: %s/%s: %lld frames %dx%d -> %s (%.2f s, %.1f fps)\n", spec.name.c_str(),
                   o->name.c_str(), static_cast<long long>(s.frames), a.width, a.height, where.c_str(), s.seconds, fps);
    }
    if (options.on_animation) options.on_animation(aplan, s, encode, bytes);
  }
  result.indicator_integrations = indicators.integrations();
  if (options.verbose && result.indicator_integrations > 0)
    std::fprintf(stderr, "cardan: debug: %s: indicator integrations (with tangent dynamics): %d\n", spec.name.c_str(),
                 result.indicator_integrations);
  return result;
}

}  // namespace cardan::output
