// A file that appears under its final name only when complete: written to "<name>.tmp-<pid>-<n>",
// flushed and checked, then renamed. Dropped without commit(), the temporary is removed, and so it
// is when the process is interrupted (SIGINT, SIGTERM, SIGHUP: install_interrupt_cleanup), so a
// failed or interrupted run never leaves a half-written output or a stray temporary behind.
// Every file cardan writes goes through here.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>

namespace cardan::io {

// A file buffer that keeps the errno of its first failed write, so that a full disk or a file
// size limit is reported as such however the bytes were written (write() or stream() <<).
class ErrnoFileBuf : public std::filebuf {
 public:
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;
  int sync() override;

 private:
  void keep(bool failed, int e) {
    if (failed && error_ == 0) error_ = e;
  }
  int error_ = 0;
};

class AtomicFile {
 public:
  // Refuses (std::runtime_error naming the file) when `path` is a folder or an existing file that
  // is not writable: a read-only output is the user's way of keeping it.
  explicit AtomicFile(std::filesystem::path path, bool binary = true);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ostream& stream() { return out_; }
  void write(std::span<const std::uint8_t> bytes);
  // Flushes, checks every write succeeded (a full disk shows here), renames; throws on failure.
  void commit();
  // The same, under another name (e.g. "<name>.partial" for the rows before a failure).
  void commit(const std::filesystem::path& as);
  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& temporary() const { return temp_; }

 private:
  std::filesystem::path path_, temp_;
  ErrnoFileBuf buf_;
  std::ostream out_{&buf_};
  int slot_ = -1;
  bool done_ = false;
};

// A temporary that other code writes (FFmpeg's muxer, under a name with ".tmp-"), registered so
// that an interrupt removes it as it removes AtomicFile's own, until this is destroyed (which
// leaves the file alone: its writer removes or renames it).
class InterruptCleanup {
 public:
  explicit InterruptCleanup(const std::filesystem::path& temporary);
  InterruptCleanup(const InterruptCleanup&) = delete;
  InterruptCleanup& operator=(const InterruptCleanup&) = delete;
  ~InterruptCleanup();

 private:
  int slot_ = -1;
};

// Writes `bytes` to `path` through an AtomicFile.
void write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

// Creates the parent folders of `path`; throws a std::runtime_error naming the folder.
void make_parent_dirs(const std::filesystem::path& path);

// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the temporaries of every open
// AtomicFile, then end the process as the signal would (exit status 128 + signal). SIGXFSZ is
// ignored, so that a file size limit fails the write (EFBIG, "File too large"), which is then
// reported and cleaned up like a full disk, instead of killing the process silently.
void install_interrupt_cleanup();

// Whether `name` looks like a temporary of AtomicFile (contains ".tmp-").
bool is_temporary_name(const std::string& name);

}  // namespace cardan::io
