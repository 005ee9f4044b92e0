// Temporaries are registered in a fixed table of paths that a signal handler can walk without
// allocating or locking (only unlink(2) is called there, which is async-signal-safe).
#include "io/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace cardan::io {

namespace {

constexpr int kSlots = 256;
constexpr std::size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
std::atomic<bool> g_used[kSlots];
std::atomic<unsigned> g_counter{0};

int register_temporary(const std::filesystem::path& p) {
  const std::string s = p.string();
  if (s.size() + 1 > kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_used[i].compare_exchange_strong(expected, true)) {
      std::memcpy(g_paths[i], s.c_str(), s.size() + 1);
      return i;
    }
  }
  return -1;  // more than kSlots files at once: this one is only removed by the destructor
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_used[slot].store(false);
}

extern "C" void remove_temporaries_and_die(int sig) {
  int removed = 0;
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i].load() && ::unlink(g_paths[i]) == 0) ++removed;
  // One line, so that an interrupted run does not end in silence; write(2) is safe here, stdio is not.
  const char* name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
  const char* tail = removed ? ": its unfinished files are removed, finished ones stay\n" : "\n";
  for (const char* part : {"\ncardan: interrupted by ", name, tail})
    if (::write(STDERR_FILENO, part, std::strlen(part)) < 0) break;
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string errno_text(int e) { return std::strerror(e); }

}  // namespace

void make_parent_dirs(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create folder " + dir.string() + ": " + ec.message());
}

bool is_temporary_name(const std::string& name) { return name.find(".tmp-") != std::string::npos; }

AtomicFile::AtomicFile(std::filesystem::path path, bool binary) : path_(std::move(path)) {
  std::error_code ec;
  const auto status = std::filesystem::status(path_, ec);
  if (std::filesystem::is_directory(status))
    throw std::runtime_error("cannot write " + path_.string() + ": it is a folder");
  // No write bit for anyone is read-only even for root, who may write it anyway.
  using std::filesystem::perms;
  if (std::filesystem::exists(status) &&
      (::access(path_.c_str(), W_OK) != 0 ||
       (status.permissions() & (perms::owner_write | perms::group_write | perms::others_write)) == perms::none))
    throw std::runtime_error("cannot write " + path_.string() + ": the file exists and is read-only; it is left as "
                             "it is: remove it, make it writable or choose another output");
  make_parent_dirs(path_);
  temp_ = path_;
  temp_ += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter.fetch_add(1));
  slot_ = register_temporary(temp_);
  if (!buf_.open(temp_, std::ios::out | (binary ? std::ios::binary | std::ios::trunc : std::ios::trunc))) {
    const int e = errno;
    unregister_temporary(slot_);
    slot_ = -1;
    throw std::runtime_error("cannot write " + temp_.string() + ": " + errno_text(e));
  }
}

AtomicFile::~AtomicFile() {
  if (!done_) {
    buf_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
  unregister_temporary(slot_);
}

InterruptCleanup::InterruptCleanup(const std::filesystem::path& temporary) : slot_(register_temporary(temporary)) {}

InterruptCleanup::~InterruptCleanup() { unregister_temporary(slot_); }

ErrnoFileBuf::int_type ErrnoFileBuf::overflow(int_type c) {
  errno = 0;
  const int_type r = std::filebuf::overflow(c);
  keep(traits_type::eq_int_type(r, traits_type::eof()) && !traits_type::eq_int_type(c, traits_type::eof()), errno);
  return r;
}

std::streamsize ErrnoFileBuf::xsputn(const char* s, std::streamsize n) {
  errno = 0;
  const std::streamsize r = std::filebuf::xsputn(s, n);
  keep(r < n, errno);
  return r;
}

int ErrnoFileBuf::sync() {
  errno = 0;
  const int r = std::filebuf::sync();
  keep(r != 0, errno);
  return r;
}

void AtomicFile::write(std::span<const std::uint8_t> bytes) {
  out_.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void AtomicFile::commit() { commit(path_); }

void AtomicFile::commit(const std::filesystem::path& as) {
  out_.flush();
  const bool flushed = static_cast<bool>(out_);
  errno = 0;
  const bool closed = buf_.close() != nullptr;
  const int close_errno = errno;
  const int write_errno = buf_.error() ? buf_.error() : close_errno;
  done_ = true;
  if (!flushed || !closed) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    unregister_temporary(slot_);
    slot_ = -1;
    throw std::runtime_error("writing " + as.string() + " failed: " +
                             (write_errno ? errno_text(write_errno) : std::string("disk full or folder not writable")));
  }
  if (::rename(temp_.c_str(), as.c_str()) != 0) {
    const int e = errno;
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    unregister_temporary(slot_);
    slot_ = -1;
    throw std::runtime_error("cannot rename " + temp_.filename().string() + " to " + as.string() + ": " + errno_text(e));
  }
  unregister_temporary(slot_);
  slot_ = -1;
}

void write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  AtomicFile file(path);
  file.write(bytes);
  file.commit();
}

void install_interrupt_cleanup() {
  struct sigaction sa{};
  sa.sa_handler = remove_temporaries_and_die;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
  std::signal(SIGXFSZ, SIG_IGN);
}

}  // namespace cardan::io
