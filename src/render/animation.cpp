// Animation outputs: integrate -> (at each frame time) poses -> draw list -> GL -> read-back ->
// PNG on worker threads.
//
// The pipeline holds `slots` = threads + 2 frame buffers, allocated once: the renderer takes a
// free buffer, reads the frame into it and queues it; a worker encodes it and hands the buffer
// back. Memory is therefore bounded by the slots whatever the animation's length, and the GL
// thread blocks (counted as `wait`) only when every buffer is still being encoded. Each frame
// is encoded on its own, so the bytes do not depend on which worker took it.
#include "render/animation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <fstream>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>

#include <sys/resource.h>
#include <unistd.h>

#include "image/png.hpp"
#include "integrate/integrate.hpp"
#include "gl/context.hpp"
#include "render/renderer.hpp"
#include "scene/table_reader.hpp"

namespace cardan::render {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU time of the process so far (all threads), s.
double process_cpu() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// MemAvailable from /proc/meminfo in bytes (0 when unknown).
std::uint64_t available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
}

std::string mib(std::uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB"; }

// The frame buffers and the PNG workers.
class EncodePool {
 public:
  EncodePool(int threads, int slots, int width, int height, int compression) : compression_(compression) {
    buffers_.resize(static_cast<std::size_t>(slots));
    for (image::Rgba8& b : buffers_) {
      b.width = width;
      b.height = height;
      b.pixels.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
      free_.push_back(&b);
    }
    for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
  }
  ~EncodePool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    for (std::thread& w : workers_) w.join();
  }

  // A free buffer (waits for one); rethrows a worker's failure.
  image::Rgba8* acquire() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return !free_.empty() || error_; });
    if (error_) std::rethrow_exception(error_);
    image::Rgba8* b = free_.front();
    free_.pop_front();
    return b;
  }
  void submit(image::Rgba8* buffer, std::filesystem::path path) {
    {
      std::lock_guard lock(mutex_);
      jobs_.push_back({buffer, std::move(path)});
    }
    cv_.notify_all();
  }
  // Waits until every queued frame is written; rethrows a worker's failure.
  void drain() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return (jobs_.empty() && busy_ == 0) || error_; });
    if (error_) std::rethrow_exception(error_);
  }
  double encode_seconds() const { return encode_seconds_; }
  std::uint64_t bytes() const { return bytes_; }

 private:
  struct Job {
    image::Rgba8* buffer;
    std::filesystem::path path;
  };
  void work() {
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
        ++busy_;
      }
      const auto t0 = Clock::now();
      std::exception_ptr failure;
      std::uint64_t size = 0;
      try {
        image::write_png(job.path, *job.buffer, image::PngOptions{0, compression_, true});
        size = std::filesystem::file_size(job.path);
      } catch (...) {
        failure = std::current_exception();
      }
      const double dt = seconds_since(t0);
      {
        std::lock_guard lock(mutex_);
        --busy_;
        encode_seconds_ += dt;
        bytes_ += size;
        if (failure && !error_) error_ = failure;
        free_.push_back(job.buffer);
      }
      cv_.notify_all();
    }
  }

  int compression_;
  std::vector<image::Rgba8> buffers_;
  std::deque<image::Rgba8*> free_;
  std::deque<Job> jobs_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  int busy_ = 0;
  std::exception_ptr error_;
  double encode_seconds_ = 0;
  std::uint64_t bytes_ = 0;
};

// Removes frame_NNNNNN.png files at index >= count left by an earlier, longer render.
void remove_stale_frames(const std::filesystem::path& dir, std::int64_t count) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 16 || name.rfind("frame_", 0) != 0 || name.substr(name.size() - 4) != ".png") continue;
    const std::string digits = name.substr(6, name.size() - 10);
    if (digits.size() < 6 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    if (std::stoll(digits) >= count) std::filesystem::remove(entry.path(), ec);
  }
}
// For --resume: removes temporaries (*.tmp-*) an interrupted run left in `dir`, and says which of
// the `count` frames are complete: present and decoding fully to width x height (others are removed).
std::vector<char> complete_frames(const std::filesystem::path& dir, std::int64_t count, int width, int height) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.path().filename().string().find(".tmp-") != std::string::npos) std::filesystem::remove(entry.path(), ec);
  std::vector<char> done(static_cast<std::size_t>(count), 0);
  for (std::int64_t i = 0; i < count; ++i) {
    const std::filesystem::path f = dir / frame_name(i);
    if (!std::filesystem::exists(f, ec)) continue;
    try {
      const image::Rgba8 im = image::read_png(f);
      done[static_cast<std::size_t>(i)] = im.width == width && im.height == height;
    } catch (const std::exception&) {
    }
    if (!done[static_cast<std::size_t>(i)]) std::filesystem::remove(f, ec);
  }
  return done;
}
}  // namespace

std::string frame_name(std::int64_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(i));
  return name;
}

std::uint64_t animation_memory_bytes(int width, int height, int samples, int slots) {
  const std::uint64_t px = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
  // Colour and depth per sample (4 bytes each), the resolve target, the frame buffers, and
  // room for llvmpipe's own state and the PNG rows.
  return px * (8ull * static_cast<std::uint64_t>(samples) + 4 + 4ull * static_cast<std::uint64_t>(slots)) + (64ull << 20);
}

AnimationSpec read_animation(const SceneSpec& scene, const OutputSpec& output) {
  std::size_t index = 0;
  for (std::size_t i = 0; i < scene.outputs.size(); ++i)
    if (&scene.outputs[i] == &output) index = i;
  const std::string file = scene.file.string();
  TableReader r(output.table, "output[" + std::to_string(index) + "]", file);
  r.allow({"name", "kind"});
  AnimationSpec a;
  a.name = output.name;
  a.width = static_cast<int>(r.integer("width", a.width, Range::closed(1, 16384)));
  a.height = static_cast<int>(r.integer("height", a.height, Range::closed(1, 16384)));
  a.fps = r.number("fps", a.fps, Range::closed(1e-3, 1e4));
  a.t_start = r.number("t_start", 0.0, Range::non_negative());
  a.t_end = r.number("t_end", scene.simulation.t_end, Range::non_negative());
  if (a.t_end < a.t_start)
    r.fail(r.has("t_end") ? "t_end" : "t_start", "t_end (" + format_number(a.t_end) + ") is before t_start (" +
                                                     format_number(a.t_start) + ")");
  a.samples = static_cast<int>(r.integer("samples", a.samples, Range::closed(1, 16)));
  a.compression = static_cast<int>(r.integer("compression", a.compression, Range::closed(0, 9)));
  a.style.trail_seconds = r.number("trail", a.style.trail_seconds, Range::non_negative());
  a.style.triads = r.boolean("triads", a.style.triads);
  a.style.cross = r.boolean("cross", a.style.cross);
  a.style.floor = r.boolean("floor", a.style.floor);
  a.style.shadows = r.boolean("shadows", a.style.shadows);
  a.style.labels = r.boolean("labels", a.style.labels);
  a.style.title = scene.name;
  const double frames = std::floor((a.t_end - a.t_start) * a.fps + 1e-9) + 1;
  if (frames > 1e8) r.fail("fps", "asks for " + format_number(frames) + " frames (at most 1e8)");
  r.allow({"camera", "overlay"});  // overlay: read by plot/overlay.hpp
  r.finish();
  return a;
}

AnimationPlan plan_animation(const SceneSpec& scene, const OutputSpec& output, const std::filesystem::path& out_root) {
  AnimationPlan plan;
  plan.spec = read_animation(scene, output);
  const AnimationSpec& a = plan.spec;
  const std::string file = scene.file.string();

  // An output may carry its own camera table; otherwise the scene's [camera] (or defaults).
  std::size_t index = 0;
  for (std::size_t i = 0; i < scene.outputs.size(); ++i)
    if (&scene.outputs[i] == &output) index = i;
  const toml::table empty;
  if (const toml::table* own = output.table.get_as<toml::table>("camera")) {
    TableReader cam(*own, "output[" + std::to_string(index) + "].camera", file);
    plan.camera_spec = read_camera(cam);
  } else {
    const toml::table* t = scene.source.get_as<toml::table>("camera");
    TableReader cam(t ? *t : empty, "camera", file);
    plan.camera_spec = read_camera(cam);
  }

  // Refuse sizes the machine cannot hold, before any context or buffer exists.
  const std::uint64_t need = animation_memory_bytes(a.width, a.height, a.samples, 4);
  const std::uint64_t have = available_memory();
  if (have > 0 && need > have / 10 * 8)
    throw std::runtime_error(file + ": output \"" + a.name + "\": " + std::to_string(a.width) + "x" +
                             std::to_string(a.height) + " with " + std::to_string(a.samples) + "x multisampling needs about " +
                             mib(need) + ", more than this machine can spare (" + mib(have) + " available)");

  plan.model = Model::compile(scene.model);
  plan.integrator = scene.integrator;
  plan.x0 = initial_state(plan.model, scene.initial);
  resolve_style(plan.model, plan.spec.style);
  const auto n = static_cast<std::int64_t>(std::floor((a.t_end - a.t_start) * a.fps + 1e-9)) + 1;
  plan.times.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) plan.times[static_cast<std::size_t>(i)] = a.t_start + static_cast<double>(i) / a.fps;

  const Style& style = plan.spec.style;
  const double r_max = *std::max_element(style.link_radius.begin(), style.link_radius.end());
  if (plan.camera_spec.framing == "run") {
    // Integrate once over the frame times and frame what the chain actually sweeps.
    std::vector<LinkPose> poses;
    Bounds& b = plan.box;
    integrate_at(plan.model, plan.integrator, plan.x0, 0.0, plan.times,
                 [&](double t, std::span<const double> x) {
                   link_poses(plan.model, x.first(static_cast<std::size_t>(plan.model.dofs())), t, poses);
                   for (const LinkPose& p : poses) {
                     b.add(p.world_p_joint, 2.5 * r_max);
                     b.add(p.world_p_end, 2.5 * r_max);
                   }
                 });
    // The shaft and its mount above the top joint.
    b.add(Eigen::Vector3d(0, 0, 0.10 * style.reach + 0.7 * style.link_radius[0]), 3.5 * style.link_radius[0]);
  } else {
    plan.box = reach_bounds(style);
  }
  plan.floor = floor_under(plan.box, style.reach);
  // Frame the floor under the chain too, so the shadows show (not for a fixed camera).
  if (plan.spec.style.floor) plan.box.add(Eigen::Vector3d(plan.floor.center.x(), plan.floor.center.y(), plan.floor.z));
  plan.camera = frame_camera(plan.camera_spec, plan.box, static_cast<double>(a.width) / a.height);
  plan.dir = out_root / scene.name / a.name;
  return plan;
}

AnimationStats render_animation(const AnimationPlan& plan, const RenderOptions& options) {
  const AnimationSpec& a = plan.spec;
  const Model& model = plan.model;
  AnimationStats stats;
  const auto t_begin = Clock::now();
  const double cpu_begin = process_cpu();
  std::filesystem::create_directories(plan.dir);

  gl::Context context;
  stats.renderer = context.info().renderer;
  Renderer renderer(a.width, a.height, a.samples);
  const int threads = std::max(1, options.threads);
  EncodePool pool(threads, threads + 2, a.width, a.height, a.compression);

  const int trail_points = static_cast<int>(std::lround(a.style.trail_seconds * a.fps)) + 1;
  Trails trails(model.links(), trail_points);
  std::vector<LinkPose> poses;
  DrawList list;
  std::int64_t frame = 0;
  const std::int64_t count = static_cast<std::int64_t>(plan.times.size());
  const std::vector<char> keep =
      options.resume ? complete_frames(plan.dir, count, a.width, a.height) : std::vector<char>(plan.times.size(), 0);
  const bool progress = options.progress;
  auto last_print = Clock::now();
  auto left_observer = Clock::now();

  const auto observe = [&](double t, std::span<const double> x) {
    const auto t0 = Clock::now();
    stats.simulate += std::chrono::duration<double>(t0 - left_observer).count();
    link_poses(model, x.first(static_cast<std::size_t>(model.dofs())), t, poses);
    trails.push(poses);
    if (keep[static_cast<std::size_t>(frame)]) {  // resume: the trail still needs every pose
      ++frame;
      ++stats.kept;
      left_observer = Clock::now();
      return;
    }
    build_draw_list(model, poses, t, a.style, plan.floor, a.style.trail_seconds > 0 ? &trails : nullptr, list);
    renderer.draw(list, plan.camera);
    renderer.finish();
    const auto t1 = Clock::now();
    image::Rgba8* buffer = pool.acquire();
    const auto t2 = Clock::now();
    renderer.read(buffer->pixels);
    const auto t3 = Clock::now();
    if (options.overlay) {
      options.overlay(frame, t, *buffer);
      context.make_current();
      stats.overlay += seconds_since(t3);
    }
    pool.submit(buffer, plan.dir / frame_name(frame));
    ++frame;
    stats.draw += std::chrono::duration<double>(t1 - t0).count();
    stats.wait += std::chrono::duration<double>(t2 - t1).count();
    stats.readback += std::chrono::duration<double>(t3 - t2).count();
    if (progress && (std::chrono::duration<double>(t3 - last_print).count() > 0.25 || frame == count)) {
      last_print = t3;
      const double el = seconds_since(t_begin);
      std::fprintf(stderr, "\r%s: frame %lld/%lld  %.1f fps ", a.name.c_str(), static_cast<long long>(frame),
                   static_cast<long long>(count), el > 0 ? static_cast<double>(frame) / el : 0.0);
      std::fflush(stderr);
    }
    left_observer = Clock::now();
  };
  integrate_at(model, plan.integrator, plan.x0, 0.0, plan.times, observe);
  pool.drain();
  if (progress) std::fputc('\n', stderr);
  remove_stale_frames(plan.dir, count);
  stats.frames = frame;
  stats.encode = pool.encode_seconds();
  stats.bytes = pool.bytes();
  stats.seconds = seconds_since(t_begin);
  stats.cpu = process_cpu() - cpu_begin;
  return stats;
}

}  // namespace cardan::render
