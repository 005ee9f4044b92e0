// The .npy header and the stored zip around the members (the layout is in npz.hpp). All
// integers of both formats are little-endian.
#include "output/npz.hpp"

#include <algorithm>
#include <stdexcept>

#include <zlib.h>

namespace cardan::output {

namespace {

constexpr std::uint32_t kLocalSig = 0x04034b50, kCentralSig = 0x02014b50, kEndSig = 0x06054b50;
constexpr std::uint16_t kVersion = 20;       // 2.0: the oldest that knows stored members in folders
constexpr std::uint16_t kDosDate = 0x21;     // 1980-01-01, the earliest a zip can say
constexpr std::uint64_t kLimit = 0xFFFFFFFFu;

void put16(std::string& s, std::uint16_t v) {
  s += static_cast<char>(v & 0xFF);
  s += static_cast<char>(v >> 8);
}

void put32(std::string& s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s += static_cast<char>((v >> (8 * k)) & 0xFF);
}

std::uint32_t get16(std::string_view s, std::size_t at) {
  return static_cast<std::uint8_t>(s[at]) | static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 1])) << 8;
}

std::uint32_t get32(std::string_view s, std::size_t at) { return get16(s, at) | get16(s, at + 2) << 16; }

std::uint32_t narrow(std::uint64_t v) {
  if (v >= kLimit) throw std::runtime_error("the archive would pass 4 GiB, which needs zip64 (not written here): write CSV instead");
  return static_cast<std::uint32_t>(v);
}

// The literal after `'key':` in a dict literal: up to the ',' or '}' that ends it, outside
// quotes, brackets and parentheses; nullopt when the key is not there.
std::optional<std::string> dict_value(std::string_view dict, std::string_view key) {
  std::string quoted(1, '\'');
  (quoted += key) += "':";
  const std::size_t k = dict.find(quoted);
  if (k == std::string_view::npos) return std::nullopt;
  std::size_t i = k + quoted.size();
  while (i < dict.size() && dict[i] == ' ') ++i;
  const std::size_t start = i;
  int depth = 0;
  char quote = 0;
  for (; i < dict.size(); ++i) {
    const char c = dict[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '(' || c == '[') {
      ++depth;
    } else if (c == ')' || c == ']') {
      if (--depth < 0) return std::nullopt;
    } else if ((c == ',' || c == '}') && depth == 0) {
      break;
    }
  }
  if (i == dict.size() || quote || depth) return std::nullopt;
  std::string v(dict.substr(start, i - start));
  while (!v.empty() && v.back() == ' ') v.pop_back();
  return v;
}

}  // namespace

std::uint32_t crc32_of(std::uint32_t crc, std::string_view bytes) {
  // zlib takes lengths as uInt: feed it in pieces that fit.
  uLong c = crc;
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - at, 1u << 30);
    c = ::crc32(c, reinterpret_cast<const Bytef*>(bytes.data() + at), static_cast<uInt>(n));
    at += n;
  }
  return static_cast<std::uint32_t>(c);
}

std::string npy_header(std::string_view descr, std::string_view shape) {
  std::string dict = "{'descr': " + std::string(descr) + ", 'fortran_order': False, 'shape': " + std::string(shape) + ", }";
  const std::size_t fixed = 10;   // magic 6, version 2, length 2
  const std::size_t padded = (fixed + dict.size() + 1 + 63) / 64 * 64;
  dict.append(padded - fixed - dict.size() - 1, ' ');
  dict += '\n';
  std::string h = "\x93NUMPY";
  h += '\x01';
  h += '\x00';
  put16(h, static_cast<std::uint16_t>(dict.size()));
  return h + dict;
}

std::optional<NpyHeader> parse_npy_header(std::string_view bytes, std::string& why) {
  if (bytes.size() < 10 || bytes.substr(0, 6) != "\x93NUMPY") {
    why = "not a .npy array (no \\x93NUMPY at its start)";
    return std::nullopt;
  }
  const int major = static_cast<std::uint8_t>(bytes[6]);
  const std::size_t fixed = major == 1 ? 10 : 12;
  if (major < 1 || major > 3 || bytes.size() < fixed) {
    why = "a .npy of format version " + std::to_string(major) + " (1 to 3 are read)";
    return std::nullopt;
  }
  const std::size_t len = major == 1 ? get16(bytes, 8) : get32(bytes, 8);
  if (bytes.size() < fixed + len) {
    why = "its .npy header is cut short";
    return std::nullopt;
  }
  const std::string_view dict = bytes.substr(fixed, len);
  NpyHeader h;
  const auto descr = dict_value(dict, "descr"), order = dict_value(dict, "fortran_order"), shape = dict_value(dict, "shape");
  if (!descr || !order || !shape) {
    why = "its .npy header is not a dict of descr, fortran_order and shape";
    return std::nullopt;
  }
  h.descr = *descr;
  h.fortran_order = *order;
  h.shape = *shape;
  h.length = fixed + len;
  return h;
}

void NpzWriter::add(const std::string& name, std::string_view bytes) {
  begin(name);
  write(bytes);
  end();
}

void NpzWriter::begin(const std::string& name) {
  Member m;
  m.name = name;
  m.offset = at_;
  std::string h;
  put32(h, kLocalSig);
  put16(h, kVersion);
  put16(h, 0);   // flags
  put16(h, 0);   // stored
  put16(h, 0);   // time
  put16(h, kDosDate);
  put32(h, 0);   // CRC-32, sizes: set by end()
  put32(h, 0);
  put32(h, 0);
  put16(h, static_cast<std::uint16_t>(name.size()));
  put16(h, 0);   // no extra field
  h += name;
  out_.write(h.data(), static_cast<std::streamsize>(h.size()));
  at_ += h.size();
  members_.push_back(std::move(m));
  open_ = true;
}

void NpzWriter::write(std::string_view bytes) {
  Member& m = members_.back();
  m.crc = crc32_of(m.crc, bytes);
  m.size += bytes.size();
  narrow(at_ + bytes.size());
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  at_ += bytes.size();
}

void NpzWriter::end() {
  const Member& m = members_.back();
  std::string fix;
  put32(fix, m.crc);
  put32(fix, narrow(m.size));
  put32(fix, narrow(m.size));
  out_.seekp(static_cast<std::streamoff>(m.offset + 14));
  out_.write(fix.data(), static_cast<std::streamsize>(fix.size()));
  out_.seekp(0, std::ios::end);
  open_ = false;
}

void NpzWriter::finish() {
  if (open_) end();
  std::string cd;
  for (const Member& m : members_) {
    put32(cd, kCentralSig);
    put16(cd, kVersion);   // made by
    put16(cd, kVersion);   // needed
    put16(cd, 0);
    put16(cd, 0);
    put16(cd, 0);
    put16(cd, kDosDate);
    put32(cd, m.crc);
    put32(cd, narrow(m.size));
    put32(cd, narrow(m.size));
    put16(cd, static_cast<std::uint16_t>(m.name.size()));
    put16(cd, 0);   // extra
    put16(cd, 0);   // comment
    put16(cd, 0);   // disk
    put16(cd, 0);   // internal attributes
    put32(cd, 0);   // external attributes
    put32(cd, narrow(m.offset));
    cd += m.name;
  }
  std::string end;
  put32(end, kEndSig);
  put16(end, 0);
  put16(end, 0);
  put16(end, static_cast<std::uint16_t>(members_.size()));
  put16(end, static_cast<std::uint16_t>(members_.size()));
  put32(end, narrow(cd.size()));
  put32(end, narrow(at_));
  put16(end, 0);
  narrow(at_ + cd.size() + end.size());
  out_.write(cd.data(), static_cast<std::streamsize>(cd.size()));
  out_.write(end.data(), static_cast<std::streamsize>(end.size()));
  at_ += cd.size() + end.size();
}

std::vector<ZipMember> read_zip_directory(std::istream& in, std::uint64_t size) {
  auto read_at = [&](std::uint64_t at, std::size_t n) {
    std::string s(n, '\0');
    in.clear();
    in.seekg(static_cast<std::streamoff>(at));
    in.read(s.data(), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in.gcount()) != n) throw std::runtime_error("cannot read it (an I/O error)");
    return s;
  };
  // The end record: the last 22 bytes, unless a comment follows it (at most 65535 bytes).
  const std::size_t tail = static_cast<std::size_t>(std::min<std::uint64_t>(size, 22 + 65535));
  if (tail < 22) throw std::runtime_error("not a whole .npz: shorter than a zip's end record (a cut file)");
  const std::string t = read_at(size - tail, tail);
  std::size_t e = std::string::npos;
  for (std::size_t i = tail - 22 + 1; i-- > 0;)
    if (get32(t, i) == kEndSig && i + 22 + get16(t, i + 20) == tail) {
      e = i;
      break;
    }
  if (e == std::string::npos) throw std::runtime_error("not a whole .npz: no end record of a zip directory (a cut file)");
  const std::uint32_t entries = get16(t, e + 10), cd_size = get32(t, e + 12), cd_at = get32(t, e + 16);
  if (get16(t, e + 4) || get16(t, e + 6) || entries != get16(t, e + 8))
    throw std::runtime_error("a zip of several disks, which cardan does not read");
  if (entries == 0xFFFF || cd_size == kLimit || cd_at == kLimit) throw std::runtime_error("a zip64 archive, which cardan does not read");
  const std::uint64_t end_at = size - tail + e;
  if (static_cast<std::uint64_t>(cd_at) + cd_size > end_at)
    throw std::runtime_error("its zip directory lies outside the file (a cut or damaged file)");
  const std::string cd = read_at(cd_at, cd_size);
  std::vector<ZipMember> members;
  for (std::size_t at = 0, k = 0; k < entries; ++k) {
    if (at + 46 > cd.size() || get32(cd, at) != kCentralSig) throw std::runtime_error("its zip directory is damaged");
    const std::uint32_t flags = get16(cd, at + 8), method = get16(cd, at + 10);
    const std::uint32_t n = get16(cd, at + 28), extra = get16(cd, at + 30), comment = get16(cd, at + 32);
    if (at + 46 + n + extra + comment > cd.size()) throw std::runtime_error("its zip directory is damaged");
    ZipMember m;
    m.name = cd.substr(at + 46, n);
    m.crc = get32(cd, at + 16);
    const std::uint32_t csize = get32(cd, at + 20), usize = get32(cd, at + 24), local = get32(cd, at + 42);
    if (flags & 1) throw std::runtime_error("member " + m.name + " is encrypted");
    if (method != 0 || csize != usize)
      throw std::runtime_error("member " + m.name + " is compressed (as np.savez_compressed writes); cardan reads stored members");
    if (csize == kLimit || local == kLimit) throw std::runtime_error("a zip64 archive, which cardan does not read");
    if (static_cast<std::uint64_t>(local) + 30 > cd_at) throw std::runtime_error("member " + m.name + " lies outside the file");
    const std::string lh = read_at(local, 30);
    if (get32(lh, 0) != kLocalSig) throw std::runtime_error("member " + m.name + " has no local header where the directory says");
    m.size = usize;
    m.data = static_cast<std::uint64_t>(local) + 30 + get16(lh, 26) + get16(lh, 28);
    if (m.data + m.size > cd_at) throw std::runtime_error("member " + m.name + " lies outside the file (a cut or damaged file)");
    members.push_back(std::move(m));
    at += 46 + n + extra + comment;
  }
  in.clear();
  return members;
}

}  // namespace cardan::output
