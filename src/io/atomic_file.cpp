#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace cardan::io {

void make_parent_dirs(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create folder " + dir.string() + ": " + ec.message());
}

AtomicFile::AtomicFile(std::filesystem::path path, bool binary) : path_(std::move(path)) {
  make_parent_dirs(path_);
  temp_ = path_;
  temp_ += ".tmp-" + std::to_string(::getpid());
  out_.open(temp_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + temp_.string() + ": " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (!done_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() { commit(path_); }

void AtomicFile::commit(const std::filesystem::path& as) {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    done_ = true;
    throw std::runtime_error("writing " + as.string() + " failed (disk full or folder not writable)");
  }
  std::error_code ec;
  std::filesystem::rename(temp_, as, ec);
  done_ = true;
  if (ec) {
    std::filesystem::remove(temp_, ec);
    throw std::runtime_error("cannot rename into " + as.string() + ": " + ec.message());
  }
}

}  // namespace cardan::io
