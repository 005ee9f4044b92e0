// The kinds of shard files, one table entry each (what their header is, which provenance keys
// all parts share, how a row names its unit), one reader of parts row by row (CSV lines, or the
// records of a scan's .npz) and one merge for all of them.
//
// The merge is a k-way merge with a known owner: unit u is in the part of shard u % N + 1, so
// for u = 0, 1, ... it copies that part's rows of u and moves on; each part is read once, in
// order. Row counts are checked as each unit ends, without keeping them (a listed part, a
// sweep's, keeps one count per value). What the streaming merge finds wrong it leaves to
// `validate`, which reads the parts whole, one after the other, and reports what a reader of
// whole parts meets first, so the message does not depend on the order the rows were met in.
#include "output/merge.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "io/atomic_file.hpp"
#include "io/format.hpp"
#include "output/scan_csv.hpp"
#include "output/scan_npz.hpp"

namespace cardan::output {

namespace {

// A part that does not belong: the message names the file (and the line).
struct Refused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A reason a kind's rule gives for refusing a part, turned into "merge: FILE:LINE: reason".
struct Refusal {
  std::string why;
};

[[noreturn]] void fail(const std::filesystem::path& f, std::size_t line, const std::string& why) {
  throw Refused("merge: " + f.string() + (line ? ":" + std::to_string(line) : "") + ": " + why);
}

std::string join_indices(const std::vector<std::size_t>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) (s += i ? "," : "") += std::to_string(v[i]);
  return s;
}

// Comma-separated unsigned integers; nullopt on anything else.
std::optional<std::vector<std::size_t>> parse_indices(const std::string& s) {
  std::vector<std::size_t> out;
  if (s.empty()) return out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = std::min(s.find(',', start), s.size());
    std::size_t v = 0;
    const auto [p, ec] = std::from_chars(s.data() + start, s.data() + comma, v);
    if (ec != std::errc() || p != s.data() + comma || comma == start) return std::nullopt;
    out.push_back(v);
    start = comma + 1;
  }
  return out;
}

// A whole decimal number (what format_double writes, or an integer); nullopt otherwise.
std::optional<double> parse_number(std::string_view field) {
  double v = 0;
  if (field.empty()) return std::nullopt;
  const auto [p, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || p != field.data() + field.size()) return std::nullopt;
  return v;
}

std::optional<std::size_t> parse_index(std::string_view field) {
  std::size_t v = 0;
  const auto [p, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (field.empty() || ec != std::errc() || p != field.data() + field.size()) return std::nullopt;
  return v;
}

// A provenance list of numbers (sweep.values, scan.x.values), or a refusal naming the key.
std::vector<double> number_list(const io::Provenance& p, const std::string& key) {
  const auto text = p.get(key);
  if (!text) throw Refusal{"records no " + key + " (not a shard of this cardan)"};
  std::vector<double> out;
  for (std::size_t start = 0; start <= text->size();) {
    const std::size_t comma = std::min(text->find(',', start), text->size());
    const auto v = parse_number(std::string_view(*text).substr(start, comma - start));
    if (!v) throw Refusal{"its " + key + " line is not a list of numbers"};
    out.push_back(*v);
    start = comma + 1;
  }
  return out;
}

}  // namespace

// What its provenance says of the whole run a part belongs to.
struct Shape {
  std::size_t total = 0;                       // units
  std::optional<std::int64_t> rows_per_unit;   // none: any number
  std::vector<double> xs, ys;                  // scan: the axes' values
};

struct PartKind {
  std::string_view name;                       // "sweep": "not a sweep ..."
  std::string_view unit, units, rows;          // "value", "values", "points"
  bool (*is_header)(std::string_view line);
  std::vector<std::string_view> same;          // provenance keys every part must share
  bool lists_units;                            // a shard names its units in `shard.values`
  std::vector<std::pair<std::size_t, std::vector<std::string_view>>> words;  // columns of words, not numbers
  Shape (*shape)(const io::Provenance& p);     // throws Refusal
  std::size_t (*unit_of)(const std::vector<std::string_view>& fields, const std::vector<double>& numbers,
                         const Shape& s);     // throws Refusal
  std::string (*unit_name)(std::size_t unit, const Shape& s);
};

namespace {

// ---- sweep files: a value's points, rows "index,value,n,t,..." ----

Shape sweep_shape(const io::Provenance& p) {
  Shape s;
  s.total = number_list(p, "sweep.values").size();
  if (const auto pt = p.get("sweep.points")) {
    const auto n = parse_index(*pt);
    if (!n) throw Refusal{"its sweep.points `" + *pt + "` is not a count"};
    s.rows_per_unit = static_cast<std::int64_t>(*n);
  }
  return s;
}

std::size_t sweep_unit(const std::vector<std::string_view>& f, const std::vector<double>&, const Shape&) {
  const auto idx = parse_index(f[0]);
  if (!idx) throw Refusal{"the index `" + std::string(f[0]) + "` is not a value index"};
  return *idx;
}

std::string sweep_unit_name(std::size_t unit, const Shape&) { return "value " + std::to_string(unit); }

// ---- scan files: a cell's indicator, rows "ix,iy,x,y,indicator,verdict,time,evaluations" ----

constexpr std::string_view kScanHeader = "ix,iy,x,y,indicator,verdict,time,evaluations";

Shape scan_shape(const io::Provenance& p) {
  Shape s;
  s.xs = number_list(p, "scan.x.values");
  s.ys = number_list(p, "scan.y.values");
  s.total = s.xs.size() * s.ys.size();
  s.rows_per_unit = 1;
  return s;
}

// The cell (ix, iy) at x, y: its number, or a refusal (`xy` gives the row's x, y as text).
template <class Text>
std::size_t scan_cell_unit(std::size_t ix, std::size_t iy, double x, double y, const Text& xy, const Shape& s) {
  if (ix >= s.xs.size()) throw Refusal{"ix " + std::to_string(ix) + " is beyond the scan's " + std::to_string(s.xs.size()) + " x values"};
  if (iy >= s.ys.size()) throw Refusal{"iy " + std::to_string(iy) + " is beyond the scan's " + std::to_string(s.ys.size()) + " y values"};
  if (x != s.xs[ix] || y != s.ys[iy])
    throw Refusal{"the cell's x, y (" + xy() + ") are not the scan's values of ix " + std::to_string(ix) + ", iy " + std::to_string(iy)};
  return iy * s.xs.size() + ix;
}

std::size_t scan_unit(const std::vector<std::string_view>& f, const std::vector<double>& numbers, const Shape& s) {
  const auto ix = parse_index(f[0]), iy = parse_index(f[1]);
  if (!ix || !iy) throw Refusal{"the cell `" + std::string(f[0]) + "," + std::string(f[1]) + "` is not a pair of indices"};
  return scan_cell_unit(*ix, *iy, numbers[2], numbers[3], [&] { return std::string(f[2]) + ", " + std::string(f[3]); }, s);
}

std::string scan_unit_name(std::size_t unit, const Shape& s) {
  const std::size_t nx = std::max<std::size_t>(1, s.xs.size());
  return "cell " + std::to_string(unit) + " (ix " + std::to_string(unit % nx) + ", iy " + std::to_string(unit / nx) + ")";
}

const PartKind kKinds[] = {
    {"sweep", "value", "values", "points", [](std::string_view l) { return l.starts_with("index,value,n,t"); },
     {"cardan", "fingerprint", "sweep.key", "sweep.values", "sweep.points"}, true, {}, sweep_shape, sweep_unit,
     sweep_unit_name},
    {"scan", "cell", "cells", "rows", [](std::string_view l) { return l == kScanHeader; },
     {"cardan", "fingerprint", "scan.fingerprint", "scan.indicator", "scan.periods", "scan.transient", "scan.threshold",
      "scan.x.key", "scan.x.values", "scan.y.key", "scan.y.values"},
     false, {{5, {"regular", "chaotic"}}}, scan_shape, scan_unit, scan_unit_name},
};

const PartKind& scan_kind() { return kKinds[1]; }

const PartKind* kind_of_header(std::string_view line) {
  for (const PartKind& k : kKinds)
    if (k.is_header(line)) return &k;
  return nullptr;
}

// "1 3 5" of the first units, and how many more.
std::string unit_list(const std::vector<std::size_t>& first, std::size_t count) {
  std::string s;
  for (std::size_t u : first) s += " " + std::to_string(u);
  if (count > first.size()) s += " ... and " + std::to_string(count - first.size()) + " more";
  return s;
}

constexpr std::size_t kShownUnits = 20;
constexpr std::size_t kChunk = 1 << 16;

}  // namespace

PartReader::~PartReader() = default;

bool PartReader::is_scan() const { return kind_ == &scan_kind(); }

std::unique_ptr<PartReader> PartReader::open(const std::filesystem::path& path, bool sharded) {
  auto file = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*file) fail(path, 0, "cannot read it");
  std::unique_ptr<PartReader> r = open(*file, path, sharded);
  r->own_ = std::move(file);
  return r;
}

std::unique_ptr<PartReader> PartReader::open(std::istream& in, const std::filesystem::path& path, bool sharded) {
  std::unique_ptr<PartReader> r(new PartReader);
  r->path_ = path;
  r->in_ = &in;
  r->sharded_ = sharded;
  char magic[4] = {};
  in.read(magic, 4);
  const bool npz = in.gcount() == 4 && looks_like_npz(std::string_view(magic, 4));
  in.clear();
  in.seekg(0);
  if (npz) {
    r->npz_ = true;
    r->kind_ = &scan_kind();
    r->header_ = kScanHeader;
    in.seekg(0, std::ios::end);
    const auto size = static_cast<std::uint64_t>(in.tellg());
    ScanNpz z;
    try {
      z = open_scan_npz(in, size);
    } catch (const std::runtime_error& e) {
      fail(path, 0, e.what());
    }
    r->provenance_ = std::move(z.provenance);
    r->records_ = z.cells;
    r->want_crc_ = z.crc;
    r->crc_ = crc32_of(0, z.npy_header);
    r->record_bytes_left_ = z.cells * kScanRecordBytes;
    in.clear();
    in.seekg(static_cast<std::streamoff>(z.data));
    r->start(0);
    return r;
  }
  std::string& line = r->line_;
  if (std::getline(in, line)) r->kind_ = kind_of_header(line);
  if (!r->kind_)
    fail(path, 1, "not a shard file of cardan (its first line is not the header of a sweep, index,value,n,t,..., "
                  "nor of a scan, " + std::string(kScanHeader) + ")");
  r->header_ = line;
  r->fields_ = 1;
  for (char c : line) r->fields_ += c == ',';
  r->lineno_ = 1;
  r->ended_ = !in.eof();
  while (std::getline(in, line)) {
    ++r->lineno_;
    r->ended_ = !in.eof();
    if (io::read_csv_comment_line(line, r->provenance_)) continue;
    r->start(r->lineno_);
    r->pending_ = true;
    return r;
  }
  fail(path, r->lineno_, "no rows and no shard lines after the header (an empty or cut file)");
}

// After the record, at the first row (`lineno`; 0 for an .npz): what the record says of the part.
void PartReader::start(std::size_t lineno) {
  const PartKind& kind = *kind_;
  // A run whose units stopped early writes <out>.partial with this line: refused by it.
  if (const auto incomplete = provenance_.get("incomplete"))
    fail(path_, 0, "is incomplete: " + *incomplete + "; run it again (with a larger integrator.max_steps, if that was the cause)");
  const auto shard_text = provenance_.get("shard");
  const auto listed = provenance_.get("shard.values");
  if (sharded_ && (!shard_text || (kind.lists_units && !listed)))
    fail(path_, lineno, std::string("not a shard: it records no `shard`") + (kind.lists_units ? " and `shard.values`" : ""));
  if (!sharded_ && shard_text) fail(path_, lineno, "is shard " + *shard_text + " of a run, not the whole file: merge the shards first");
  try {
    shape_ = std::make_unique<Shape>(kind.shape(provenance_));
  } catch (const Refusal& r) {
    fail(path_, lineno, r.why);
  }
  total_ = shape_->total;
  if (shard_text) {
    try {
      shard_ = runs::parse_shard(*shard_text);
    } catch (const std::exception&) {
      fail(path_, lineno, "its shard line `" + *shard_text + "` is not I/N");
    }
  }
  if (kind.lists_units && listed) {
    const auto idx = parse_indices(*listed);
    if (!idx) fail(path_, lineno, "its shard.values line `" + *listed + "` is not a list of indices");
    listed_ = true;
    listed_units_ = *idx;
    sorted_units_ = *idx;
    std::sort(sorted_units_.begin(), sorted_units_.end());
  }
}

bool PartReader::holds(std::size_t unit) const {
  if (listed_) return std::binary_search(sorted_units_.begin(), sorted_units_.end(), unit);
  return unit < total_ && unit % static_cast<std::size_t>(shard_.count) == static_cast<std::size_t>(shard_.index - 1);
}

std::vector<std::size_t> PartReader::units() const { return listed_ ? listed_units_ : runs::shard_values(total_, shard_); }

[[noreturn]] void PartReader::fail_row(const std::string& why) const {
  if (npz_) fail(path_, 0, "cells.npy record " + std::to_string(record_) + ": " + why);
  fail(path_, lineno_, why);
}

bool PartReader::next() {
  if (done_) return false;
  const bool row = npz_ ? next_npz() : next_csv();
  if (!row) {
    finish();
    done_ = true;
  }
  return row;
}

bool PartReader::next_csv() {
  if (!pending_) {
    if (!std::getline(*in_, line_)) {
      if (!ended_) fail(path_, lineno_, "the last row does not end its line (a cut file)");
      return false;
    }
    ++lineno_;
    ended_ = !in_->eof();
  }
  pending_ = false;
  const PartKind& kind = *kind_;
  if (line_.empty()) fail(path_, lineno_, "empty line among the rows");
  f_.clear();
  for (std::size_t i = 0, start = 0; i <= line_.size(); ++i)
    if (i == line_.size() || line_[i] == ',') {
      f_.emplace_back(line_.data() + start, i - start);
      start = i + 1;
    }
  if (f_.size() != fields_)
    fail(path_, lineno_, "the row has " + std::to_string(f_.size()) + " fields, the header " + std::to_string(fields_) +
                             " (a truncated or damaged file)");
  numbers_.assign(f_.size(), 0.0);
  for (std::size_t k = 0; k < f_.size(); ++k) {
    const auto w = std::find_if(kind.words.begin(), kind.words.end(), [&](const auto& c) { return c.first == k; });
    if (w == kind.words.end()) {
      const auto v = parse_number(f_[k]);
      if (!v) fail(path_, lineno_, "field " + std::to_string(k + 1) + " `" + std::string(f_[k]) + "` is not a number");
      numbers_[k] = *v;
    } else if (std::find(w->second.begin(), w->second.end(), f_[k]) == w->second.end()) {
      std::string choices;
      for (std::size_t i = 0; i < w->second.size(); ++i) (choices += i ? " or " : "") += w->second[i];
      fail(path_, lineno_, "field " + std::to_string(k + 1) + " `" + std::string(f_[k]) + "` is not " + choices);
    }
  }
  std::size_t unit = 0;
  try {
    unit = kind.unit_of(f_, numbers_, *shape_);
  } catch (const Refusal& r) {
    fail(path_, lineno_, r.why);
  }
  tally(unit);
  return true;
}

std::size_t PartReader::unit_of_cell(const runs::ScanCell& c) const {
  try {
    return scan_cell_unit(c.ix, c.iy, c.x, c.y, [&] { return format_double(c.x) + ", " + format_double(c.y); }, *shape_);
  } catch (const Refusal& r) {
    fail_row(r.why);
  }
}

bool PartReader::next_npz() {
  if (record_ == records_) {
    if (crc_ != want_crc_) fail(path_, 0, "its cells.npy does not match its CRC-32 (a damaged file)");
    return false;
  }
  if (chunk_at_ == chunk_.size()) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(record_bytes_left_, kChunk / kScanRecordBytes * kScanRecordBytes));
    chunk_.resize(n);
    in_->read(chunk_.data(), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_->gcount()) != n) fail(path_, 0, "its cells.npy is cut short (an I/O error, or a file cut while merging)");
    crc_ = crc32_of(crc_, chunk_);
    record_bytes_left_ -= n;
    chunk_at_ = 0;
  }
  record_at_ = chunk_at_;
  chunk_at_ += kScanRecordBytes;
  const std::string_view rec = std::string_view(chunk_).substr(record_at_, kScanRecordBytes);
  ++record_;
  if (static_cast<std::uint8_t>(rec[32]) > 1)
    fail_row("its chaotic byte is " + std::to_string(static_cast<std::uint8_t>(rec[32])) + ", not 0 or 1 (a damaged file)");
  tally(unit_of_cell(decode_scan_record(rec)));
  return true;
}

// Counts the row of `unit`, after the checks a row's unit gets: held by the part, in order.
void PartReader::tally(std::size_t unit) {
  const PartKind& kind = *kind_;
  if (!holds(unit))
    fail_row("a row of " + kind.unit_name(unit, *shape_) + ", which the " +
             (sharded_ ? "shard does not hold (" + (kind.lists_units ? "shard.values: " + join_indices(listed_units_)
                                                                     : "shard " + shard_.text() + " of " +
                                                                           std::to_string(total_) + " " + std::string(kind.units)) +
                             ")"
                       : std::string("run does not have")));
  if (current_ && unit < *current_)
    fail_row("a row of " + kind.unit_name(unit, *shape_) + " after rows of " + kind.unit_name(*current_, *shape_) +
             ": not in the order cardan writes (" + std::string(kind.units) + " ascending)");
  if (!current_ || unit != *current_) {
    close_unit();
    // Held units between the last one and this have no rows.
    if (!listed_ && shape_->rows_per_unit && !first_empty_) {
      const std::size_t step = static_cast<std::size_t>(shard_.count), first = static_cast<std::size_t>(shard_.index - 1);
      const std::size_t next_held = current_ ? *current_ + step : first;
      if (next_held < unit) first_empty_ = next_held;
    }
    current_ = unit;
    current_rows_ = 0;
  }
  unit_ = unit;
  ++current_rows_;
}

void PartReader::close_unit() {
  if (!current_) return;
  if (listed_) counts_[*current_] = current_rows_;
  else if (shape_->rows_per_unit && current_rows_ != *shape_->rows_per_unit && !first_miscount_)
    first_miscount_ = std::make_pair(*current_, current_rows_);
}

// The part's end: a shard dealt I/N must have rows for each of its units (one without is
// named here; a listed part's counts are checked with the others'). A file claiming more
// units than it has rows for is refused at its first unit without rows, without listing them.
void PartReader::finish() {
  close_unit();
  if (!listed_ && shape_->rows_per_unit && !first_empty_) {
    const std::size_t step = static_cast<std::size_t>(shard_.count), first = static_cast<std::size_t>(shard_.index - 1);
    const std::size_t next_held = current_ ? *current_ + step : first;
    if (next_held < total_) first_empty_ = next_held;
  }
  if (first_empty_)
    fail(path_, 0, kind_->unit_name(*first_empty_, *shape_) + " has 0 " + std::string(kind_->rows) + ", the scene asks for " +
                       std::to_string(*shape_->rows_per_unit) + " (a run that stopped early, or a cut file)");
}

void PartReader::append_csv(std::string& out) const {
  if (npz_) return append_scan_row(out, cell());
  (out += line_) += '\n';
}

runs::ScanCell PartReader::cell() const {
  if (npz_) return decode_scan_record(std::string_view(chunk_).substr(record_at_, kScanRecordBytes));
  runs::ScanCell c;
  c.ix = static_cast<std::size_t>(numbers_[0]);
  c.iy = static_cast<std::size_t>(numbers_[1]);
  c.x = numbers_[2];
  c.y = numbers_[3];
  c.value = numbers_[4];
  c.chaotic = f_[5] == "chaotic";
  c.time = numbers_[6];
  c.evaluations = static_cast<std::int64_t>(numbers_[7]);
  return c;
}

void PartReader::append_record(std::string& out) const {
  if (npz_) out.append(chunk_, record_at_, kScanRecordBytes);
  else append_scan_record(out, cell());
}

// The checks that need several parts, or a part's counts, as a reader of whole parts makes them.
struct PartChecks {
  // The same kind, header, run and shard count; each part's units those of its shard.
  static void against_each_other(const std::vector<std::unique_ptr<PartReader>>& parts) {
    const PartReader& first = *parts.front();
    const PartKind& kind = first.kind();
    for (const auto& pp : parts) {
      const PartReader& p = *pp;
      if (&p.kind() != &kind)
        fail(p.path(), 1, "is a " + std::string(p.kind().name) + " file, " + first.path().string() + " a " + std::string(kind.name) + " file");
      if (p.header() != first.header()) fail(p.path(), 1, "its header differs from " + first.path().string() + "'s");
      for (std::string_view key : kind.same) {
        const auto a = first.provenance().get(key), b = p.provenance().get(key);
        if (a == b) continue;
        std::string why = "comes from another run than " + first.path().string() + ": its `" + std::string(key) + "` is " +
                          b.value_or("(none)") + ", not " + a.value_or("(none)");
        if (key == "cardan") why += " (another cardan build)";
        if (key == "fingerprint") {
          // Name the scene values that differ, as --resume does, rather than two hashes alone.
          std::vector<std::string> diff;
          for (std::string& d : io::differences(first.provenance(), p.provenance()))
            if (d.rfind("shard", 0) != 0) diff.push_back(std::move(d));  // shards differ in these by design
          for (std::size_t k = 0; k < diff.size() && k < 12; ++k) why += "\n  " + diff[k];
          if (diff.size() > 12) why += "\n  ... and " + std::to_string(diff.size() - 12) + " more";
        }
        fail(p.path(), 0, why);
      }
      if (p.shard().count != first.shard().count)
        fail(p.path(), 0, "is shard " + p.shard().text() + ", the others are of " + std::to_string(first.shard().count));
      if (p.listed_) {
        const std::vector<std::size_t> expect = runs::shard_values(p.total(), p.shard());
        if (p.listed_units_ != expect)
          fail(p.path(), 0, "shard " + p.shard().text() + " of " + std::to_string(p.total()) + " " + std::string(kind.units) +
                                " holds " + join_indices(expect) + ", this file says " + join_indices(p.listed_units_));
      }
    }
  }

  // Every unit of the run in exactly one part; with `counts` (the parts read to their end),
  // with the rows the run writes. `where` names the parts in the message of missing units,
  // which lists them only with `counts`: before the rows are read, a part's record may claim
  // any number of units (a refusal of its rows comes first, from reading the parts whole).
  static void coverage(const std::vector<const PartReader*>& parts, const std::string& where, bool counts) {
    const PartReader& first = *parts.front();
    const PartKind& kind = first.kind();
    const Shape& shape = *first.shape_;
    auto owner_before = [&](std::size_t i, std::size_t unit) -> const PartReader* {
      for (std::size_t k = 0; k < i; ++k)
        if (parts[k]->holds(unit)) return parts[k];
      return nullptr;
    };
    auto miscount = [&](const PartReader& p, std::size_t unit, std::int64_t got) {
      fail(p.path(), 0, kind.unit_name(unit, shape) + " has " + std::to_string(got) + " " + std::string(kind.rows) +
                            ", the scene asks for " + std::to_string(*shape.rows_per_unit) +
                            " (a run that stopped early, or a cut file)");
    };
    auto twice = [&](const PartReader& p, const PartReader& q, std::size_t unit) {
      fail(p.path(), 0, q.path() == p.path() ? std::string("given twice")
                                             : kind.unit_name(unit, shape) + " is in " + q.path().string() + " too");
    };
    std::size_t covered = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const PartReader& p = *parts[i];
      if (p.listed_) {
        std::vector<std::size_t> seen;
        for (std::size_t unit : p.listed_units_) {
          if (unit >= p.total())
            fail(p.path(), 0, std::string(kind.unit) + " " + std::to_string(unit) + " is beyond the " + std::string(kind.name) +
                                  "'s " + std::to_string(p.total()));
          if (const PartReader* q = owner_before(i, unit)) twice(p, *q, unit);
          if (std::find(seen.begin(), seen.end(), unit) != seen.end()) twice(p, p, unit);
          seen.push_back(unit);
          const auto c = p.counts_.find(unit);
          const std::int64_t got = c == p.counts_.end() ? 0 : c->second;
          if (counts && shape.rows_per_unit && got != *shape.rows_per_unit) miscount(p, unit, got);
        }
        covered += seen.size();
        continue;
      }
      // Dealt I/N: its units are index - 1, index - 1 + N, ...; another part holds them all
      // or none, so the first tells.
      const std::size_t first_unit = static_cast<std::size_t>(p.shard().index - 1);
      if (first_unit >= p.total()) continue;
      if (const PartReader* q = owner_before(i, first_unit)) twice(p, *q, first_unit);
      if (counts && p.first_miscount_) miscount(p, p.first_miscount_->first, p.first_miscount_->second);
      covered += (p.total() - first_unit + static_cast<std::size_t>(p.shard().count) - 1) / static_cast<std::size_t>(p.shard().count);
    }
    if (covered == first.total()) return;
    if (!counts) throw Refused("merge: " + std::string(kind.units) + " missing from " + where);
    std::vector<std::size_t> missing;
    std::size_t count = 0;
    for (std::size_t u = 0; u < first.total(); ++u)
      if (!owner_before(parts.size(), u) && count++ < kShownUnits) missing.push_back(u);
    std::string shards;
    for (int k = 1; k <= first.shard().count; ++k) {
      bool have = false;
      for (const PartReader* p : parts) have |= p->shard().index == k;
      if (!have) ((shards += ' ') += std::to_string(k) + "/") += std::to_string(first.shard().count);
    }
    throw Refused("merge: " + std::string(kind.units) + " missing from " + where + ":" + unit_list(missing, count) +
                  (shards.empty() ? "" : " (run shard" + shards + ")"));
  }
};

namespace {

std::vector<const PartReader*> pointers(const std::vector<std::unique_ptr<PartReader>>& parts) {
  std::vector<const PartReader*> out;
  for (const auto& p : parts) out.push_back(p.get());
  return out;
}

// The parts read whole, one after the other, then checked against each other and counted:
// throws the first problem, in that order.
void validate(const std::vector<std::filesystem::path>& paths) {
  std::vector<std::unique_ptr<PartReader>> parts;
  for (const auto& path : paths) {
    parts.push_back(PartReader::open(path));
    while (parts.back()->next()) {
    }
  }
  PartChecks::against_each_other(parts);
  PartChecks::coverage(pointers(parts), "the parts", true);
}

bool names_npz(const std::filesystem::path& p) { return p.extension() == ".npz"; }

// The merge itself, every check made on the way; throws Refused for a part that does not belong.
void stream_merge(const std::filesystem::path& out, const std::vector<std::filesystem::path>& paths) {
  std::vector<std::unique_ptr<PartReader>> parts;
  for (const auto& path : paths) parts.push_back(PartReader::open(path));
  PartChecks::against_each_other(parts);
  PartChecks::coverage(pointers(parts), "the parts", false);
  const PartReader& first = *parts.front();
  const bool npz = names_npz(out);
  if (npz && !first.is_scan())
    throw std::runtime_error("merge: " + out.string() + ": an .npz holds a scan's cells; a " + std::string(first.kind().name) +
                             " merges to CSV");
  // The part of each shard index: unit u is in part index_of[u % N] (coverage).
  const std::size_t n = static_cast<std::size_t>(first.shard().count);
  std::vector<std::size_t> index_of(n, parts.size());
  std::vector<bool> has_row(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    index_of[static_cast<std::size_t>(parts[i]->shard().index - 1)] = i;
    has_row[i] = parts[i]->next();
  }
  io::Provenance merged = first.provenance();
  std::erase_if(merged.fields, [](const auto& f) { return f.first == "shard" || f.first == "shard.values"; });
  io::AtomicFile file(out);
  std::optional<ScanNpzWriter> archive;
  if (npz) archive.emplace(file.stream(), merged, first.total());
  else file.stream() << first.header() << '\n' << io::csv_comment_lines(merged);
  std::string buffer;
  auto flush = [&] {
    if (npz) archive->add_record(buffer);
    else file.stream().write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    buffer.clear();
  };
  for (std::size_t u = 0; u < first.total(); ++u) {
    const std::size_t i = index_of[u % n];
    PartReader& p = *parts[i];
    while (has_row[i] && p.unit() == u) {
      if (npz) p.append_record(buffer);
      else p.append_csv(buffer);
      if (buffer.size() >= kChunk) flush();
      has_row[i] = p.next();
    }
  }
  flush();
  PartChecks::coverage(pointers(parts), "the parts", true);
  if (archive) archive->finish();
  file.commit();
}

}  // namespace

Part read_part(std::istream& in, const std::filesystem::path& path, bool sharded) {
  const std::unique_ptr<PartReader> r = PartReader::open(in, path, sharded);
  while (r->next()) {
  }
  Part part;
  part.path = path;
  part.kind = &r->kind();
  part.header = r->header();
  part.provenance = r->provenance();
  part.shard = r->shard();
  part.total = r->total();
  part.units = r->units();
  return part;
}

void check_part(std::istream& in, const std::filesystem::path& name) { (void)read_part(in, name); }

void check_complete(const PartReader& part) { PartChecks::coverage({&part}, "the file " + part.path().string(), true); }

void merge_parts(const std::filesystem::path& out, const std::vector<std::filesystem::path>& paths) {
  if (paths.empty()) throw std::runtime_error("merge: no parts given");
  try {
    stream_merge(out, paths);
  } catch (const Refused& e) {
    validate(paths);
    throw;
  }
}

}  // namespace cardan::output
