// NumPy's .npz container, as far as cardan writes and reads it: a zip archive of .npy arrays,
// stored (not deflated), written in one pass and read member by member without loading it.
//
// A .npy member (NumPy's format 1.0): the magic "\x93NUMPY", the version 1 0, a little-endian
// uint16 header length, then a Python dict literal
//   {'descr': <dtype>, 'fortran_order': False, 'shape': (n,), }
// padded with spaces and ended by '\n' so that the data start at a multiple of 64 bytes, then the
// data, C order. np.load reads only those three keys (it refuses others), so whatever else a file
// records goes into a member of its own.
//
// The zip (PKWARE APPNOTE 6.3): per member a local header, the data, and at the end the central
// directory and its end record. Members are stored (method 0), their time 1980-01-01 00:00, so
// the same arrays always make the same bytes. The CRC-32 of a member streamed in is known only
// after its data: the writer leaves it 0 in the local header and seeks back to set it. No zip64:
// a member and the archive stay below 4 GiB (the writer refuses more, naming the limit).
#pragma once

#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace cardan::output {

// The bytes of a .npy header for an array of `descr` (a dtype literal: "'<f8'" or a list of
// fields) and shape `shape` (a tuple literal: "(12,)", "()"), padded to 64 bytes.
std::string npy_header(std::string_view descr, std::string_view shape);

// A .npy header read back: its dict's values as the literals they are, and its length in bytes.
struct NpyHeader {
  std::string descr, fortran_order, shape;
  std::size_t length = 0;   // magic to the '\n', where the data start
};

// Parses the header at the start of `bytes` (at least its first 10 bytes and its dict); nullopt
// with `why` set when it is not one.
std::optional<NpyHeader> parse_npy_header(std::string_view bytes, std::string& why);

// Writes a stored zip of members to a seekable stream, in one pass.
class NpzWriter {
 public:
  explicit NpzWriter(std::ostream& out) : out_(out) {}
  // A whole member.
  void add(const std::string& name, std::string_view bytes);
  // A member written in pieces: begin, write..., end.
  void begin(const std::string& name);
  void write(std::string_view bytes);
  void end();
  // The central directory and its end; the archive is complete after it.
  void finish();

 private:
  struct Member {
    std::string name;
    std::uint32_t crc = 0;
    std::uint64_t size = 0, offset = 0;
  };
  std::ostream& out_;
  std::vector<Member> members_;
  std::uint64_t at_ = 0;   // bytes written so far
  bool open_ = false;
};

// A member of a zip archive, from its central directory: where its data start and how long
// they are (stored members only).
struct ZipMember {
  std::string name;
  std::uint32_t crc = 0;
  std::uint64_t size = 0;
  std::uint64_t data = 0;   // offset of its first byte in the archive
};

// The members of the stored zip archive `in` (seekable, `size` bytes). Throws
// std::runtime_error with the reason (no file name: the caller adds it) when it is not a whole
// zip cardan can read: cut short, compressed, encrypted, zip64, or a member outside the file.
std::vector<ZipMember> read_zip_directory(std::istream& in, std::uint64_t size);

// The CRC-32 (zip's) of `bytes` continued from `crc` (0 to start).
std::uint32_t crc32_of(std::uint32_t crc, std::string_view bytes);

}  // namespace cardan::output
