// `cardan info FILE...`: what a file cardan wrote records about where it came from (the cardan
// version, the scene and its fingerprint, the resolved scene, a sweep's values and shard, ...).
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "app/commands.hpp"
#include "hash/library.hpp"
#include "image/png.hpp"
#include "io/provenance.hpp"
#include "output/scan_npz.hpp"
#if CARDAN_WITH_GL
#include "output/figure_file.hpp"
#include "output/video_sink.hpp"
#endif

namespace cardan::app {

namespace {

struct InfoArgs {
  std::vector<std::string> files;
  bool resolved = false;
};

// The first bytes of a file.
std::string head(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

std::optional<io::Provenance> provenance_of(const std::string& path) {
  const std::string magic = head(path, 8);
  if (magic == "\x89PNG\r\n\x1a\n") return io::from_png_text_chunks(image::read_png_text(path));
  if (output::looks_like_npz(magic)) return output::scan_npz_provenance(path);
#if CARDAN_WITH_GL
  if (output::looks_like_video(magic)) return output::video_provenance(path);
  if (output::looks_like_pdf(magic) || output::looks_like_svg(magic)) return output::figure_provenance(path, magic);
#else
  if (magic.starts_with("%PDF") || magic.starts_with("<?xml") || magic.substr(4, 4) == "ftyp" ||
      magic.starts_with("\x1a\x45\xdf\xa3") || magic.starts_with("GIF8"))
    throw std::runtime_error(path + ": videos and vector figures are read by a cardan built with GL (this one is not)");
#endif
  const auto first = magic.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && magic[first] == '{') return io::read_json_provenance(path);
  // A hash library by its name or by its first line, whatever it is called.
  if ((path.size() > 7 && path.compare(path.size() - 7, 7, ".hashes") == 0) || head(path, 64).starts_with("# cardan hash library"))
    return hash::load_library(path).provenance;
  return io::read_csv_provenance(path);
}

void run_info(const InfoArgs& a) {
  int failed = 0;
  for (const std::string& f : a.files) {
    std::optional<io::Provenance> p;
    try {
      p = provenance_of(f);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cardan: info: %s\n", e.what());
      ++failed;
      continue;
    }
    std::printf("%s\n", f.c_str());
    if (!p || (p->version.empty() && p->fingerprint.empty())) {
      std::printf("  records no cardan provenance\n");
      continue;
    }
    std::printf("  cardan: %s\n  scene: %s\n  fingerprint: %s\n", p->version.c_str(), p->scene.c_str(), p->fingerprint.c_str());
    for (const auto& [k, v] : p->fields) std::printf("  %s: %s\n", k.c_str(), v.c_str());
    if (a.resolved)
      for (const auto& l : p->resolved) std::printf("  resolved: %s\n", l.c_str());
    else if (!p->resolved.empty())
      std::printf("  resolved scene: %zu values (--resolved prints them)\n", p->resolved.size());
  }
  if (failed) throw Exit{1};
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto a = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Print where a file cardan wrote came from (version, scene, fingerprint)");
  cmd->footer(
      "Every file cardan writes records it: CSV files in # lines after the header, PNGs in text\n"
      "chunks, JSON in a \"provenance\" field, hash libraries in a [provenance] table, videos (mp4,\n"
      "webm, gif) in their \"comment\" tag, PDFs in the Info dictionary's /Keywords, SVGs in a\n"
      "<metadata> element, a scan's .npz in its provenance.npy. The kind of file is told from its first bytes, not its name.\n"
      "Example:\n  cardan info out/kseries/sweep.csv out/double_overlay/overlay/frame_000000.png --resolved\n"
      "  cardan info out/swing/swing.mp4 out/paper_fig2/fig2.pdf");
  cmd->add_option("FILE", a->files, "Files written by cardan")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--resolved", a->resolved, "Also print every value of the resolved scene");
  cmd->callback([a] { run_info(*a); });
}

}  // namespace cardan::app
