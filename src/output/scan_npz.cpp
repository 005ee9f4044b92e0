// A scan archive's two members (the layout is in scan_npz.hpp). Records are written byte by
// byte little-endian, so the file is the same on any machine; the doubles go in as their bits.
#include "output/scan_npz.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cardan::output {

namespace {

constexpr std::string_view kDescr =
    "[('ix', '<i4'), ('iy', '<i4'), ('x', '<f8'), ('y', '<f8'), ('indicator', '<f8'), ('chaotic', '|b1'), "
    "('time', '<f8'), ('evaluations', '<i8')]";

void put(std::string& s, std::uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) s += static_cast<char>((v >> (8 * k)) & 0xFF);
}

std::uint64_t get(std::string_view s, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int k = 0; k < bytes; ++k) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(s[at + k])) << (8 * k);
  return v;
}

// A literal without its spaces (np.save and cardan space a dtype alike, but need not).
std::string unspaced(std::string_view s) {
  std::string out;
  for (char c : s)
    if (c != ' ') out += c;
  return out;
}

const ZipMember* member(const std::vector<ZipMember>& members, std::string_view name) {
  const auto it = std::find_if(members.begin(), members.end(), [&](const ZipMember& m) { return m.name == name; });
  return it == members.end() ? nullptr : &*it;
}

std::string read_at(std::istream& in, std::uint64_t at, std::size_t n) {
  std::string s(n, '\0');
  in.clear();
  in.seekg(static_cast<std::streamoff>(at));
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

}  // namespace

std::string_view scan_cells_descr() { return kDescr; }

void append_scan_record(std::string& out, const runs::ScanCell& c) {
  put(out, static_cast<std::uint32_t>(c.ix), 4);
  put(out, static_cast<std::uint32_t>(c.iy), 4);
  put(out, std::bit_cast<std::uint64_t>(c.x), 8);
  put(out, std::bit_cast<std::uint64_t>(c.y), 8);
  put(out, std::bit_cast<std::uint64_t>(c.value), 8);
  out += static_cast<char>(c.chaotic ? 1 : 0);
  put(out, std::bit_cast<std::uint64_t>(c.time), 8);
  put(out, static_cast<std::uint64_t>(c.evaluations), 8);
}

runs::ScanCell decode_scan_record(std::string_view r) {
  runs::ScanCell c;
  c.ix = static_cast<std::uint32_t>(get(r, 0, 4));
  c.iy = static_cast<std::uint32_t>(get(r, 4, 4));
  c.x = std::bit_cast<double>(get(r, 8, 8));
  c.y = std::bit_cast<double>(get(r, 16, 8));
  c.value = std::bit_cast<double>(get(r, 24, 8));
  c.chaotic = r[32] != 0;
  c.time = std::bit_cast<double>(get(r, 33, 8));
  c.evaluations = static_cast<std::int64_t>(get(r, 41, 8));
  return c;
}

bool looks_like_npz(std::string_view first) { return first.starts_with("PK\x03\x04"); }

ScanNpzWriter::ScanNpzWriter(std::ostream& out, const io::Provenance& provenance, std::size_t cells)
    : zip_(out), cells_(cells) {
  const std::string text = io::record_text(provenance);
  zip_.add("provenance.npy", npy_header("'|S" + std::to_string(text.size()) + "'", "()") + text);
  zip_.begin("cells.npy");
  zip_.write(npy_header(kDescr, std::string(1, '(') + std::to_string(cells) + ",)"));
}

void ScanNpzWriter::flush() {
  added_ += buffer_.size() / kScanRecordBytes;
  zip_.write(buffer_);
  buffer_.clear();
}

void ScanNpzWriter::finish() {
  flush();
  if (added_ != cells_)
    throw std::logic_error("scan archive: " + std::to_string(added_) + " cells written, the header says " + std::to_string(cells_));
  zip_.end();
  zip_.finish();
}

void write_scan_npz(std::ostream& out, const io::Provenance& provenance, const std::vector<runs::ScanCell>& cells) {
  ScanNpzWriter w(out, provenance, cells.size());
  for (const runs::ScanCell& c : cells) w.add(c);
  w.finish();
}

ScanNpz open_scan_npz(std::istream& in, std::uint64_t size) {
  const std::vector<ZipMember> members = read_zip_directory(in, size);
  const ZipMember* cells = member(members, "cells.npy");
  const ZipMember* prov = member(members, "provenance.npy");
  if (!cells || !prov) throw std::runtime_error("an .npz without cells.npy and provenance.npy: not a scan archive of cardan");
  std::string why;
  ScanNpz z;
  // The record: a 0-d bytes array of "key: value" lines.
  {
    if (prov->size > (1u << 26)) throw std::runtime_error("its provenance.npy is too large for a record (" + std::to_string(prov->size) + " bytes)");
    const std::string bytes = read_at(in, prov->data, static_cast<std::size_t>(prov->size));
    if (bytes.size() != prov->size) throw std::runtime_error("its provenance.npy is cut short");
    if (crc32_of(0, bytes) != prov->crc) throw std::runtime_error("its provenance.npy does not match its CRC-32 (a damaged file)");
    const auto h = parse_npy_header(bytes, why);
    if (!h) throw std::runtime_error("its provenance.npy is " + why);
    const std::string_view text = std::string_view(bytes).substr(h->length);
    if (h->shape != "()" || unspaced(h->descr) != "'|S" + std::to_string(text.size()) + "'")
      throw std::runtime_error("its provenance.npy is not the bytes of a record (descr " + h->descr + ", shape " + h->shape + ")");
    // numpy drops trailing NULs of a bytes value; a record has none.
    auto p = io::from_record_text(text.substr(0, text.find('\0')));
    if (!p) throw std::runtime_error("its provenance.npy holds no provenance lines");
    z.provenance = std::move(*p);
  }
  const std::string head = read_at(in, cells->data, static_cast<std::size_t>(std::min<std::uint64_t>(cells->size, 4096)));
  const auto h = parse_npy_header(head, why);
  if (!h) throw std::runtime_error("its cells.npy is " + why);
  if (unspaced(h->descr) != unspaced(kDescr) || h->fortran_order != "False")
    throw std::runtime_error("its cells.npy is not the cells cardan writes: dtype " + h->descr + ", not " + std::string(kDescr));
  std::uint64_t n = 0;
  const std::string shape = unspaced(h->shape);
  const auto [p, ec] = std::from_chars(shape.data() + std::min<std::size_t>(1, shape.size()), shape.data() + shape.size(), n);
  if (shape.size() < 4 || shape.front() != '(' || ec != std::errc() || std::string_view(p) != ",)")
    throw std::runtime_error("its cells.npy is not one row of cells (shape " + h->shape + ")");
  if (n > (cells->size - h->length) / kScanRecordBytes || h->length + n * kScanRecordBytes != cells->size)
    throw std::runtime_error("its cells.npy has " + std::to_string(cells->size - h->length) + " bytes of cells, its shape says " +
                             std::to_string(n) + " cells of " + std::to_string(kScanRecordBytes) + " (a cut or damaged file)");
  z.cells = n;
  z.data = cells->data + h->length;
  z.crc = cells->crc;
  z.npy_header = head.substr(0, h->length);
  return z;
}

io::Provenance scan_npz_provenance(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read it");
  try {
    return open_scan_npz(in, std::filesystem::file_size(path)).provenance;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace cardan::output
