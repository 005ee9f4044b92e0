// A file that appears under its final name only when complete: written to "<name>.tmp-<pid>",
// flushed and checked, then renamed. Dropped without commit(), the temporary is removed, so an
// interrupted or failed run never leaves a half-written output behind.
#pragma once

#include <filesystem>
#include <fstream>

namespace cardan::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path, bool binary = false);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ostream& stream() { return out_; }
  // Flushes, checks every write succeeded (a full disk shows here), renames; throws on failure.
  void commit();
  // The same, under another name (e.g. "<name>.partial" for the rows before a failure).
  void commit(const std::filesystem::path& as);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, temp_;
  std::ofstream out_;
  bool done_ = false;
};

// Creates the parent folders of `path`; throws a std::runtime_error naming the folder.
void make_parent_dirs(const std::filesystem::path& path);

}  // namespace cardan::io
