// The options of cardan itself (commands.hpp add_global_options): --gl, accepted before or after
// any subcommand, and --version.
#include <cstdio>
#include <string>

#include "app/commands.hpp"
#include "gl/context.hpp"
#include "io/version.hpp"

namespace cardan::app {

namespace {

// --version: the version, the GL backends compiled in and the context the backend request gives.
// Prints what it knows and throws when no context can be made.
std::string version_text() {
  std::string backends;
  for (const std::string& b : gl::compiled_backends()) backends += (backends.empty() ? "" : ", ") + b;
  std::string text = "cardan " + std::string(io::build_version()) + "\nGL backends compiled in: " + backends;
  try {
    const gl::Backend request = gl::backend_request();
    const gl::Context context(request);
    const gl::ContextInfo& i = context.info();
    return text + "\nGL context (asked for " + gl::backend_name(request) + "): " + i.backend +
           "\n  GL_VENDOR    " + i.vendor + "\n  GL_RENDERER  " + i.renderer + "\n  GL_VERSION   " + i.version;
  } catch (...) {
    std::printf("%s\n", text.c_str());
    std::fflush(stdout);  // before main's error line on stderr
    throw;
  }
}

}  // namespace

void add_global_options(CLI::App& app) {
  const auto set_gl = [](const std::string& v) { gl::set_backend_request(gl::parse_backend(v, "--gl")); };
  const std::string help = "OpenGL backend: auto (EGL, then OSMesa), egl or osmesa; overrides CARDAN_GL";
  app.add_option_function<std::string>("--gl", set_gl, help)->check(CLI::IsMember({"auto", "egl", "osmesa"}));
  for (CLI::App* sub : app.get_subcommands({}))
    sub->add_option_function<std::string>("--gl", set_gl, help)->check(CLI::IsMember({"auto", "egl", "osmesa"}));
  app.set_version_flag("--version", version_text,
                       "Print the version (with its git description) and the GL stack, then exit");
}

}  // namespace cardan::app
