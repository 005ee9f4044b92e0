// `cardan hash [--bits 64|256] [--json] FILE...`: pixel SHA-256 and imagehash-compatible
// average, difference and perceptual hashes of PNG files. Every file is reported; a file that
// cannot be read gets an error line on stderr, and the exit status is then 1.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "io/json.hpp"
#include "hash/hash_file.hpp"

namespace cardan::app {
namespace {

struct HashArgs {
  int bits = 64;
  bool json = false;
  std::vector<std::string> files;
};

// Hashes every file, prints the results, and throws Exit{1} if any file failed.
void run_hash(const HashArgs& args) {
  const int hash_size = args.bits == 256 ? 16 : 8;
  std::vector<hash::FileHashes> results;
  int failed = 0;
  for (const std::string& file : args.files) {
    try {
      results.push_back(hash::hash_png_file(file, hash_size));
      if (!args.json) {
        const auto& h = results.back();
        std::printf("%s  ahash %s  dhash %s  phash %s  %dx%d  %s\n", h.sha256.c_str(),
                    h.ahash.c_str(), h.dhash.c_str(), h.phash.c_str(), h.width, h.height,
                    h.file.c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cardan: hash: error: %s\n", e.what());
      ++failed;
    }
  }
  if (args.json) {
    io::Json doc = io::Json::array();
    for (const auto& h : results)
      doc.push_back({{"file", h.file}, {"width", h.width}, {"height", h.height}, {"sha256", h.sha256},
                     {"ahash", h.ahash}, {"dhash", h.dhash}, {"phash", h.phash}});
    std::fputs(io::json_text(doc).c_str(), stdout);
  }
  std::fflush(stdout);
  if (failed > 0) {
    std::fprintf(stderr, "cardan: hash: %d of %zu files could not be hashed\n", failed,
                 args.files.size());
    throw Exit{1};
  }
}

}  // namespace

void add_hash_command(CLI::App& app) {
  auto args = std::make_shared<HashArgs>();
  CLI::App* cmd = app.add_subcommand(
      "hash",
      "Hash PNG files: SHA-256 of the decoded RGBA8 pixels (top row first, alpha 255 where the\n"
      "file has none) and average, difference and perceptual hashes equal to Python imagehash's\n"
      "str(average_hash(im)), str(dhash(im)), str(phash(im)) for im = PIL.Image.open(FILE).\n"
      "Output, one line per file: SHA256  ahash H  dhash H  phash H  WxH  FILE\n"
      "Example:\n"
      "  cardan hash --bits 256 --json out/frame_0000.png");
  cmd->add_option("--bits", args->bits, "Perceptual hash length: 64 (hash_size 8) or 256 (hash_size 16)")
      ->check(CLI::IsMember({64, 256}))
      ->default_val(64);
  cmd->add_flag("--json", args->json,
                "Print a JSON list of {file, width, height, sha256, ahash, dhash, phash}");
  cmd->add_option("FILE", args->files, "PNG files")->required();
  cmd->callback([args] { run_hash(*args); });
}

}  // namespace cardan::app
