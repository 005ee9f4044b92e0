// Drawing a DrawList with GL 4.5 core. Order per frame:
//   clear -> floor (grid, alpha-faded edge, no depth write; both saved, samples and resolved
//   pixels, while the camera and floor stay the same) -> soft contact shadows (one
//   instanced quad per caster, blended with GL_MIN) -> opaque meshes (instanced unit cylinder
//   and unit sphere, back faces culled) -> trails (alpha, depth-tested, no depth write) ->
//   points -> labels (screen space: text::FontCache layouts drawn by gl::TextPainter, the same
//   text engine as the figures').
// Shadows are analytic (distance to the caster seen from above) on small quads: on llvmpipe a
// flattened-geometry shadow pass cost ~8 ms per 720p frame and a per-floor-pixel loop over
// the casters ~5 ms; the quads cost little and give soft edges.
// After the first frame only the rectangles the moving parts can cover are restored, cleared and
// resolved (dynamic_rects: the boxes of their projected vertices; the rest is the saved frame).
// One instance is 23 floats: origin(3), R columns(9), scale(3), colour+stripe width(4),
// stripe colour+taper(4). Triads become cylinders with cone heads here.
#include "render/renderer.hpp"

#include <algorithm>
#include <iterator>
#include <limits>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace cardan::render {

namespace {
constexpr int kFloats = 23;
constexpr int kSegments = 40;              // around a cylinder
constexpr int kSlices = 32, kStacks = 16;  // of the sphere

// Appends one instance to `out`.
void push_instance(std::vector<float>& out, const Eigen::Vector3d& origin, const Eigen::Matrix3d& R,
                   const Eigen::Vector3d& scale, Color c, double stripe_width, Color s, double taper) {
  const double v[kFloats] = {origin.x(), origin.y(), origin.z(), R(0, 0), R(1, 0), R(2, 0), R(0, 1), R(1, 1),
                             R(2, 1),    R(0, 2),    R(1, 2),    R(2, 2), scale.x(), scale.y(), scale.z(),
                             c.r,        c.g,        c.b,        stripe_width, s.r, s.g, s.b, taper};
  for (double x : v) out.push_back(static_cast<float>(x));
}

// A frame with z along `axis` (unit).
Eigen::Matrix3d frame_z(const Eigen::Vector3d& axis) {
  Eigen::Matrix3d R;
  const Eigen::Vector3d x = axis.unitOrthogonal();
  R.col(0) = x;
  R.col(1) = axis.cross(x);
  R.col(2) = axis;
  return R;
}

// The sRGB encoding of a linear colour (the shaders' srgb_encode, for the clear colour).
Color encode_srgb(Color c) {
  auto e = [](float x) {
    const double v = std::clamp(static_cast<double>(x), 0.0, 1.0);
    return static_cast<float>(v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055);
  };
  return {e(c.r), e(c.g), e(c.b)};
}

// Column-major float copy of a 4x4 matrix, for glUniformMatrix4fv.
void to_floats(const Eigen::Matrix4d& m, float out[16]) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[4 * c + r] = static_cast<float>(m(r, c));
}
// A conservative rectangle of the pixels some geometry can touch: world points projected by
// the camera's view-projection, each grown by a pad in px, plus rectangles in window pixels;
// everything grown by 2 px more (float against double positions, rasterisation rules). A point
// at or behind the eye plane gives the whole frame (a triangle through it can reach anywhere;
// with every vertex in front, a projected triangle lies in the box of its projected vertices).
class ScreenBox {
 public:
  ScreenBox(const Eigen::Matrix4d& view_proj, int width, int height) : vp_(view_proj), w_(width), h_(height) {}

  void add(const Eigen::Vector3d& p, double pad) {
    const Eigen::Vector4d c = vp_ * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    if (!(c.w() > 1e-9)) {
      all_ = true;
      return;
    }
    const double x = (0.5 * c.x() / c.w() + 0.5) * w_, y = (0.5 * c.y() / c.w() + 0.5) * h_;
    add_pixels(x - pad, y - pad, x + pad, y + pad);
  }
  void add_pixels(double x0, double y0, double x1, double y1) {
    x0_ = std::min(x0_, x0), y0_ = std::min(y0_, y0);
    x1_ = std::max(x1_, x1), y1_ = std::max(y1_, y1);
  }
  gl::PixelRect rect() const {
    if (all_) return {0, 0, w_, h_};
    if (!(x0_ <= x1_ && y0_ <= y1_)) return {};
    const auto clamp = [](double v, int hi) { return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(hi))); };
    gl::PixelRect r{clamp(std::floor(x0_) - 2, w_), clamp(std::floor(y0_) - 2, h_), clamp(std::ceil(x1_) + 2, w_),
                    clamp(std::ceil(y1_) + 2, h_)};
    return r.empty() ? gl::PixelRect{} : r;
  }

 private:
  Eigen::Matrix4d vp_;
  int w_, h_;
  double x0_ = std::numeric_limits<double>::infinity(), y0_ = x0_, x1_ = -x0_, y1_ = -x0_;
  bool all_ = false;
};
}  // namespace

Renderer::Renderer(int width, int height, int samples)
    : target_(width, height, samples),
      mesh_program_("mesh.vert", "mesh.frag"),
      floor_program_("floor.vert", "floor.frag"),
      line_program_("line.vert", "line.frag"),
      shadow_program_("shadow.vert", "shadow.frag") {
  using namespace gl;
  // Unit cylinder: radius 1, z in [0, 1]; side with radial normals, two flat caps.
  std::vector<float> v;
  std::vector<std::uint32_t> idx;
  auto vert = [&](double x, double y, double z, double nx, double ny, double nz) {
    for (double f : {x, y, z, nx, ny, nz}) v.push_back(static_cast<float>(f));
    return static_cast<std::uint32_t>(v.size() / 6 - 1);
  };
  const double tau = 2 * std::numbers::pi;
  for (int k = 0; k <= kSegments; ++k) {
    const double a = tau * k / kSegments, c = std::cos(a), s = std::sin(a);
    vert(c, s, 0, c, s, 0);
    vert(c, s, 1, c, s, 0);
  }
  for (int k = 0; k < kSegments; ++k) {
    const std::uint32_t b0 = 2 * k, t0 = 2 * k + 1, b1 = 2 * k + 2, t1 = 2 * k + 3;
    idx.insert(idx.end(), {b0, b1, t1, b0, t1, t0});
  }
  for (int cap = 0; cap < 2; ++cap) {
    const double z = cap, nz = cap ? 1 : -1;
    const std::uint32_t centre = vert(0, 0, z, 0, 0, nz);
    for (int k = 0; k <= kSegments; ++k) {
      const double a = tau * k / kSegments;
      vert(std::cos(a), std::sin(a), z, 0, 0, nz);
    }
    for (int k = 0; k < kSegments; ++k) {
      const std::uint32_t a = centre + 1 + k, b = centre + 2 + k;
      if (cap) idx.insert(idx.end(), {centre, a, b});
      else idx.insert(idx.end(), {centre, b, a});
    }
  }
  make_mesh(cylinder_, v, idx);

  // Unit sphere (normal = position); z is the polar axis.
  v.clear();
  idx.clear();
  for (int i = 0; i <= kStacks; ++i) {
    const double th = std::numbers::pi * i / kStacks;
    for (int j = 0; j <= kSlices; ++j) {
      const double ph = tau * j / kSlices;
      const double x = std::sin(th) * std::cos(ph), y = std::sin(th) * std::sin(ph), z = std::cos(th);
      vert(x, y, z, x, y, z);
    }
  }
  for (int i = 0; i < kStacks; ++i)
    for (int j = 0; j < kSlices; ++j) {
      const std::uint32_t a = i * (kSlices + 1) + j, b = a + kSlices + 1;
      idx.insert(idx.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  make_mesh(sphere_, v, idx);

  // Both meshes read their instances from one buffer (cylinders first, then spheres); the
  // attribute offsets are set per draw.
  GenBuffers(1, &instance_vbo_);

  const float corners[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
  GenVertexArrays(1, &floor_vao_);
  GenBuffers(1, &floor_vbo_);
  BindVertexArray(floor_vao_);
  BindBuffer(GL_ARRAY_BUFFER, floor_vbo_);
  BufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  EnableVertexAttribArray(0);

  // Shadow quads: the floor's corners per vertex, one caster (a.xyz, r, b.xyz) per instance.
  GenVertexArrays(1, &shadow_vao_);
  GenBuffers(1, &shadow_vbo_);
  BindVertexArray(shadow_vao_);
  BindBuffer(GL_ARRAY_BUFFER, floor_vbo_);
  VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  EnableVertexAttribArray(0);
  BindBuffer(GL_ARRAY_BUFFER, shadow_vbo_);
  VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 7 * sizeof(float), nullptr);
  VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), reinterpret_cast<void*>(4 * sizeof(float)));
  EnableVertexAttribArray(1);
  EnableVertexAttribArray(2);
  VertexAttribDivisor(1, 1);
  VertexAttribDivisor(2, 1);

  GenVertexArrays(1, &line_vao_);
  GenBuffers(1, &line_vbo_);
  BindVertexArray(0);
  check_error("creating the renderer's buffers");
}

Renderer::~Renderer() {
  using namespace gl;
  for (Mesh* m : {&cylinder_, &sphere_}) {
    DeleteVertexArrays(1, &m->vao);
    DeleteBuffers(1, &m->vbo);
    DeleteBuffers(1, &m->ibo);
  }
  const GLuint vaos[] = {floor_vao_, shadow_vao_, line_vao_};
  const GLuint bufs[] = {instance_vbo_, floor_vbo_, shadow_vbo_, line_vbo_};
  DeleteVertexArrays(3, vaos);
  DeleteBuffers(4, bufs);
}

void Renderer::make_mesh(Mesh& mesh, const std::vector<float>& vertices, const std::vector<std::uint32_t>& indices) {
  using namespace gl;
  GenVertexArrays(1, &mesh.vao);
  GenBuffers(1, &mesh.vbo);
  GenBuffers(1, &mesh.ibo);
  BindVertexArray(mesh.vao);
  BindBuffer(GL_ARRAY_BUFFER, mesh.vbo);
  BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(), GL_STATIC_DRAW);
  VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  EnableVertexAttribArray(0);
  EnableVertexAttribArray(1);
  BindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.ibo);
  BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
             GL_STATIC_DRAW);
  for (GLuint a = 2; a <= 8; ++a) {
    EnableVertexAttribArray(a);
    VertexAttribDivisor(a, 1);
  }
  BindVertexArray(0);
  mesh.count = static_cast<GLsizei>(indices.size());
}

void Renderer::pack_instances(const DrawList& list) {
  instances_.clear();
  for (const Cylinder& c : list.cylinders)
    push_instance(instances_, c.base, c.world_R, {c.radius, c.radius, c.length}, c.color, c.stripe_width,
                  c.stripe_color, c.top_ratio);
  static const Color axis_color[3] = {srgb(215, 40, 35), srgb(40, 170, 60), srgb(35, 90, 220)};
  for (const Triad& t : list.triads)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = t.world_R.col(k).normalized();
      const Eigen::Matrix3d R = frame_z(a);
      const double shaft = 0.78 * t.length;
      push_instance(instances_, t.origin, R, {t.radius, t.radius, shaft}, axis_color[k], 0, axis_color[k], 1);
      push_instance(instances_, t.origin + shaft * a, R, {2.4 * t.radius, 2.4 * t.radius, t.length - shaft},
                    axis_color[k], 0, axis_color[k], 0);
    }
  cylinder_instances_ = instances_.size() / kFloats;
  for (const Sphere& s : list.spheres)
    push_instance(instances_, s.center, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(s.radius), s.color, 0,
                  s.color, 1);
  sphere_instances_ = instances_.size() / kFloats - cylinder_instances_;

  using namespace gl;
  BindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
  if (instances_.size() > instance_capacity_) {
    instance_capacity_ = std::max<std::size_t>(instances_.size() * 2, 64 * kFloats);
    BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(instance_capacity_ * sizeof(float)), nullptr, GL_STREAM_DRAW);
  }
  BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(instances_.size() * sizeof(float)), instances_.data());
}

namespace {
// Points a mesh VAO's instance attributes at instance `first` of the shared buffer.
void bind_instances(GLuint vao, GLuint vbo, std::size_t first) {
  using namespace gl;
  BindVertexArray(vao);
  BindBuffer(GL_ARRAY_BUFFER, vbo);
  const GLsizei stride = kFloats * sizeof(float);
  const std::size_t base = first * kFloats * sizeof(float);
  const int sizes[7] = {3, 3, 3, 3, 3, 4, 4};
  std::size_t off = 0;
  for (GLuint a = 0; a < 7; ++a) {
    VertexAttribPointer(2 + a, sizes[a], GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(base + off * sizeof(float)));
    off += sizes[a];
  }
}
}  // namespace

void Renderer::draw(const DrawList& list, const Camera& camera) {
  using namespace gl;
  const float scale_px = static_cast<float>(height()) / 720.0f;
  target_.bind();
  float vp[16];
  to_floats(camera.view_proj(), vp);
  pack_instances(list);

  // The background and floor depend only on the camera and the floor: drawn once and saved,
  // samples and resolved pixels (on llvmpipe the 4x floor costs ~8 ms a 720p frame). Each frame
  // then touches only the rectangles its moving parts can cover (dynamic_rects): the samples the
  // last frame drew over are copied back from the saved ones, the depth is cleared and the
  // samples resolved there alone, and the resolved frame is the saved one elsewhere. Resolving
  // a 720p frame whole cost llvmpipe ~10 ms of CPU; the chain covers a fifth of it or less.
  const Floor& f = list.floor;
  const float static_key[] = {vp[0], vp[1], vp[2], vp[3], vp[4], vp[5], vp[6], vp[7], vp[8], vp[9], vp[10], vp[11], vp[12],
                       vp[13], vp[14], vp[15], list.background.r, list.background.g, list.background.b,
                       static_cast<float>(f.enabled), static_cast<float>(f.z), static_cast<float>(f.center.x()),
                       static_cast<float>(f.center.y()), static_cast<float>(f.half_size), static_cast<float>(f.spacing),
                       f.color.r, f.color.g, f.color.b, f.line_color.r, f.line_color.g, f.line_color.b};
  const bool cached = static_key_.size() == std::size(static_key) &&
                      std::equal(std::begin(static_key), std::end(static_key), static_key_.begin());
  Enable(GL_BLEND);
  BlendEquation(GL_FUNC_ADD);
  BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  Disable(GL_CULL_FACE);
  DepthMask(GL_FALSE);
  Disable(GL_DEPTH_TEST);
  if (cached) {
    target_.restore_resolved();
    for (const PixelRect& r : drawn_) target_.restore_color(r);
  } else {
    const Color bg = encode_srgb(list.background);
    ClearColor(bg.r, bg.g, bg.b, 1.0f);
    Clear(GL_COLOR_BUFFER_BIT);
    if (f.enabled) {
      floor_program_.use();
      UniformMatrix4fv(floor_program_.uniform("u_view_proj"), 1, GL_FALSE, vp);
      Uniform2f(floor_program_.uniform("u_center"), static_cast<float>(f.center.x()), static_cast<float>(f.center.y()));
      Uniform1f(floor_program_.uniform("u_half"), static_cast<float>(f.half_size));
      Uniform1f(floor_program_.uniform("u_floor_z"), static_cast<float>(f.z));
      Uniform1f(floor_program_.uniform("u_spacing"), static_cast<float>(f.spacing));
      Uniform3f(floor_program_.uniform("u_floor_color"), f.color.r, f.color.g, f.color.b);
      Uniform3f(floor_program_.uniform("u_line_color"), f.line_color.r, f.line_color.g, f.line_color.b);
      BindVertexArray(floor_vao_);
      DrawArrays(GL_TRIANGLES, 0, 6);
    }
    target_.save_background();
    static_key_.assign(std::begin(static_key), std::end(static_key));
  }
  const bool shadows = f.enabled && f.shadows;
  if (shadows) pack_casters(list);
  pack_lines(list);
  layout_labels(list);
  dynamic_rects(camera, f, shadows);
  target_.clear_depth(drawn_.front());
  Enable(GL_BLEND);
  BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  DepthMask(GL_FALSE);
  if (shadows) draw_shadows(list, vp);

  mesh_program_.use();
  UniformMatrix4fv(mesh_program_.uniform("u_view_proj"), 1, GL_FALSE, vp);
  const Eigen::Vector3d fwd = (camera.target - camera.eye).normalized();
  const Eigen::Vector3d right = fwd.cross(camera.up).normalized();
  const Eigen::Vector3d up = right.cross(fwd);
  // Key light from the upper left behind the viewer, fill from the right: fixed to the camera,
  // so every view is lit alike.
  const Eigen::Vector3d key = (-0.45 * right + 0.75 * up - 0.5 * fwd).normalized();
  const Eigen::Vector3d fill = (0.8 * right - 0.1 * up - 0.6 * fwd).normalized();
  Uniform3f(mesh_program_.uniform("u_eye"), static_cast<float>(camera.eye.x()), static_cast<float>(camera.eye.y()),
            static_cast<float>(camera.eye.z()));
  Uniform3f(mesh_program_.uniform("u_key_dir"), static_cast<float>(key.x()), static_cast<float>(key.y()),
            static_cast<float>(key.z()));
  Uniform3f(mesh_program_.uniform("u_fill_dir"), static_cast<float>(fill.x()), static_cast<float>(fill.y()),
            static_cast<float>(fill.z()));

  Disable(GL_BLEND);
  Enable(GL_DEPTH_TEST);
  DepthFunc(GL_LESS);
  DepthMask(GL_TRUE);
  Enable(GL_CULL_FACE);
  CullFace(GL_BACK);
  bind_instances(cylinder_.vao, instance_vbo_, 0);
  DrawElementsInstanced(GL_TRIANGLES, cylinder_.count, GL_UNSIGNED_INT, nullptr, static_cast<GLsizei>(cylinder_instances_));
  bind_instances(sphere_.vao, instance_vbo_, cylinder_instances_);
  DrawElementsInstanced(GL_TRIANGLES, sphere_.count, GL_UNSIGNED_INT, nullptr, static_cast<GLsizei>(sphere_instances_));
  Disable(GL_CULL_FACE);

  // Trails and points: one buffer of (x, y, z, r, g, b, a) vertices (pack_lines).
  if (!line_vertices_.empty()) {
    BindVertexArray(line_vao_);
    BindBuffer(GL_ARRAY_BUFFER, line_vbo_);
    if (line_vertices_.size() > line_capacity_) {
      line_capacity_ = line_vertices_.size() * 2;
      BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(line_capacity_ * sizeof(float)), nullptr, GL_STREAM_DRAW);
      VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), nullptr);
      VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 7 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
      EnableVertexAttribArray(0);
      EnableVertexAttribArray(1);
    }
    BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(line_vertices_.size() * sizeof(float)), line_vertices_.data());
    line_program_.use();
    UniformMatrix4fv(line_program_.uniform("u_view_proj"), 1, GL_FALSE, vp);
    Enable(GL_BLEND);
    BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    DepthMask(GL_FALSE);
    Uniform1i(line_program_.uniform("u_round"), 0);
    GLint first = 0;
    for (const Polyline& l : list.lines) {
      LineWidth(std::max(1.0f, l.width_px * scale_px));
      DrawArrays(GL_LINE_STRIP, first, static_cast<GLsizei>(l.points.size()));
      first += static_cast<GLint>(l.points.size());
    }
    LineWidth(1.0f);
    if (!list.points.empty()) {
      Enable(GL_PROGRAM_POINT_SIZE);
      Uniform1i(line_program_.uniform("u_round"), 1);
      for (const Point& p : list.points) {
        Uniform1f(line_program_.uniform("u_point_size"), std::max(1.0f, p.size_px * scale_px));
        DrawArrays(GL_POINTS, first++, 1);
      }
      Disable(GL_PROGRAM_POINT_SIZE);
    }
    DepthMask(GL_TRUE);
    Disable(GL_BLEND);
  }

  if (!labels_.empty()) draw_labels();
  BindVertexArray(0);
  for (const PixelRect& r : drawn_) target_.resolve(r);
  check_error("drawing a frame");
}

void Renderer::pack_casters(const DrawList& list) {
  casters_.clear();
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
    for (double x : {a.x(), a.y(), a.z(), r, b.x(), b.y(), b.z()}) casters_.push_back(static_cast<float>(x));
  };
  for (const Cylinder& c : list.cylinders)
    if (c.casts_shadow) add(c.base, c.base + c.length * c.world_R.col(2), c.radius);
  for (const Sphere& sp : list.spheres)
    if (sp.casts_shadow) add(sp.center, sp.center, sp.radius);
}

void Renderer::pack_lines(const DrawList& list) {
  const float scale_px = static_cast<float>(height()) / 720.0f;
  line_vertices_.clear();
  line_pad_px_ = 0;
  for (const Polyline& l : list.lines) {
    for (std::size_t k = 0; k < l.points.size(); ++k) {
      const Eigen::Vector3d& p = l.points[k];
      const float a = k < l.alpha.size() ? l.alpha[k] : 1.0f;
      line_vertices_.insert(line_vertices_.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                   static_cast<float>(p.z()), l.color.r, l.color.g, l.color.b, a});
    }
    line_pad_px_ = std::max(line_pad_px_, 0.5 * std::max(1.0f, l.width_px * scale_px));
  }
  for (const Point& p : list.points) {
    line_vertices_.insert(line_vertices_.end(), {static_cast<float>(p.position.x()), static_cast<float>(p.position.y()),
                                                 static_cast<float>(p.position.z()), p.color.r, p.color.g, p.color.b, 1.0f});
    line_pad_px_ = std::max(line_pad_px_, 0.5 * std::max(1.0f, p.size_px * scale_px));
  }
}

void Renderer::draw_shadows(const DrawList& list, const float* vp) {
  using namespace gl;
  if (casters_.empty()) return;
  BindVertexArray(shadow_vao_);
  BindBuffer(GL_ARRAY_BUFFER, shadow_vbo_);
  if (casters_.size() > shadow_capacity_) {
    shadow_capacity_ = casters_.size() * 2;
    BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(shadow_capacity_ * sizeof(float)), nullptr, GL_STREAM_DRAW);
  }
  BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(casters_.size() * sizeof(float)), casters_.data());
  const Floor& f = list.floor;
  shadow_program_.use();
  UniformMatrix4fv(shadow_program_.uniform("u_view_proj"), 1, GL_FALSE, vp);
  Uniform1f(shadow_program_.uniform("u_floor_z"), static_cast<float>(f.z));
  Uniform3f(shadow_program_.uniform("u_floor_color"), f.color.r, f.color.g, f.color.b);
  Uniform3f(shadow_program_.uniform("u_shadow_color"), f.shadow_color.r, f.shadow_color.g, f.shadow_color.b);
  BlendEquation(GL_MIN);
  DrawArraysInstanced(GL_TRIANGLES, 0, 6, static_cast<GLsizei>(casters_.size() / 7));
  BlendEquation(GL_FUNC_ADD);
}

void Renderer::layout_labels(const DrawList& list) {
  const float scale_px = static_cast<float>(height()) / 720.0f;
  labels_.resize(list.labels.size());
  for (std::size_t i = 0; i < list.labels.size(); ++i) {
    const Label& label = list.labels[i];
    const int size = std::max(6, static_cast<int>(std::lround(label.size_px * scale_px)));
    PlacedLabel& out = labels_[i];
    try {
      out.layout = label.markup ? fonts_.layout(label.text, text::FontFace::sans, size)
                                : fonts_.layout_plain(label.text, text::FontFace::sans, size);
    } catch (const text::TextError& e) {
      throw std::runtime_error(std::string("frame label: ") + e.what() + "; labels = false draws none");
    }
    // Pen on the baseline, one pixel size below the label's top edge, on whole pixels (the atlas
    // is sampled texel for pixel).
    out.x = static_cast<int>(std::round(static_cast<float>(label.x * width())));
    out.y = static_cast<int>(std::round(static_cast<float>(label.y * height()))) + size;
    out.color = encode_srgb(label.color);
  }
}

void Renderer::draw_labels() {
  using namespace gl;
  Enable(GL_BLEND);
  BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  Disable(GL_DEPTH_TEST);
  for (const PlacedLabel& l : labels_)
    text_.draw(l.layout, {l.x, l.y}, false, {l.color.r, l.color.g, l.color.b, 1.0f},
               {static_cast<float>(width()), static_cast<float>(height())});
  Disable(GL_BLEND);
  Enable(GL_DEPTH_TEST);
}

void Renderer::dynamic_rects(const Camera& camera, const Floor& floor, bool shadows) {
  const int w = width(), h = height();
  drawn_.clear();
  if (full_frames_) {
    drawn_.push_back({0, 0, w, h});
    return;
  }
  ScreenBox box(camera.view_proj(), w, h);
  // Mesh instances: the unit cylinder (|x|, |y| <= 1, z in [0, 1], the top radius scaled by the
  // taper) and the unit sphere (|x|, |y|, |z| <= 1), by their frames: the corners of the
  // boxes around them.
  const std::size_t n = instances_.size() / kFloats;
  for (std::size_t i = 0; i < n; ++i) {
    const float* v = &instances_[i * kFloats];
    const Eigen::Vector3d o(v[0], v[1], v[2]);
    Eigen::Matrix3d R;
    R << v[3], v[6], v[9], v[4], v[7], v[10], v[5], v[8], v[11];
    const Eigen::Vector3d scale(v[12], v[13], v[14]);
    const double radial = std::max(1.0f, v[22]);
    const double z0 = i < cylinder_instances_ ? 0.0 : -1.0;
    for (double x : {-radial, radial})
      for (double y : {-radial, radial})
        for (double z : {z0, 1.0}) box.add(o + R * scale.cwiseProduct(Eigen::Vector3d(x, y, z)), 0);
  }
  // Trails and points, grown by half the widest line or point.
  for (std::size_t i = 0; i + 7 <= line_vertices_.size(); i += 7)
    box.add(Eigen::Vector3d(line_vertices_[i], line_vertices_[i + 1], line_vertices_[i + 2]), line_pad_px_);
  drawn_.push_back(box.rect());
  // Shadow quads, as shaders/shadow.vert grows them: on the floor, away from the chain above it
  // (one box around both would hold much floor neither draws on), and without depth.
  ScreenBox floor_box(camera.view_proj(), w, h);
  if (shadows)
    for (std::size_t i = 0; i + 7 <= casters_.size(); i += 7) {
      const float* c = &casters_[i];
      const double r = c[3];
      const auto soft = [&](double z) { return r + 0.08 * std::max(z - floor.z, 0.0); };
      const double grow = r + std::max(soft(c[2]), soft(c[6]));
      const double x0 = std::min(c[0], c[4]) - grow, x1 = std::max(c[0], c[4]) + grow;
      const double y0 = std::min(c[1], c[5]) - grow, y1 = std::max(c[1], c[5]) + grow;
      for (double x : {x0, x1})
        for (double y : {y0, y1}) floor_box.add(Eigen::Vector3d(x, y, floor.z), 0);
    }
  drawn_.push_back(floor_box.rect());
  // Each label apart (they are far from the chain): its glyphs' bitmaps (top-left origin, y down).
  for (const PlacedLabel& l : labels_) {
    ScreenBox glyphs(camera.view_proj(), w, h);
    for (const text::PlacedGlyph& g : l.layout.glyphs) {
      const double gx = l.x + g.x, gy = l.y + g.y;
      glyphs.add_pixels(gx, h - gy - g.glyph->height, gx + g.glyph->width, h - gy);
    }
    drawn_.push_back(glyphs.rect());
  }
}

void Renderer::finish() const { gl::Finish(); }

void Renderer::read(std::span<std::uint8_t> out) const { target_.read(out); }

}  // namespace cardan::render
