// The kinds of shard files, one table entry each (what their header is, which provenance keys
// all parts share, how a row names its unit), and one reader and one merge for all of them.
#include "output/merge.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "io/atomic_file.hpp"

namespace cardan::output {

namespace {

// A reason a kind's rule gives for refusing a part, turned into "merge: FILE:LINE: reason".
struct Refusal {
  std::string why;
};

[[noreturn]] void fail(const std::filesystem::path& f, std::size_t line, const std::string& why) {
  throw std::runtime_error("merge: " + f.string() + (line ? ":" + std::to_string(line) : "") + ": " + why);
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
  std::size_t (*unit_of)(const std::vector<std::string_view>& fields, const Shape& s);   // throws Refusal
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

std::size_t sweep_unit(const std::vector<std::string_view>& f, const Shape&) {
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

std::size_t scan_unit(const std::vector<std::string_view>& f, const Shape& s) {
  const auto ix = parse_index(f[0]), iy = parse_index(f[1]);
  if (!ix || !iy) throw Refusal{"the cell `" + std::string(f[0]) + "," + std::string(f[1]) + "` is not a pair of indices"};
  if (*ix >= s.xs.size()) throw Refusal{"ix " + std::to_string(*ix) + " is beyond the scan's " + std::to_string(s.xs.size()) + " x values"};
  if (*iy >= s.ys.size()) throw Refusal{"iy " + std::to_string(*iy) + " is beyond the scan's " + std::to_string(s.ys.size()) + " y values"};
  if (*parse_number(f[2]) != s.xs[*ix] || *parse_number(f[3]) != s.ys[*iy])
    throw Refusal{"the cell's x, y (" + std::string(f[2]) + ", " + std::string(f[3]) + ") are not the scan's values of ix " +
                  std::to_string(*ix) + ", iy " + std::to_string(*iy)};
  return *iy * s.xs.size() + *ix;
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

const PartKind* kind_of_header(std::string_view line) {
  for (const PartKind& k : kKinds)
    if (k.is_header(line)) return &k;
  return nullptr;
}

// "1 3 5" of the first units, and how many more.
std::string unit_list(const std::vector<std::size_t>& units) {
  constexpr std::size_t shown = 20;
  std::string s;
  for (std::size_t i = 0; i < std::min(shown, units.size()); ++i) s += " " + std::to_string(units[i]);
  if (units.size() > shown) s += " ... and " + std::to_string(units.size() - shown) + " more";
  return s;
}

Part read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot read it");
  return read_part(in, path);
}

}  // namespace

Part read_part(std::istream& in, const std::filesystem::path& path, bool sharded) {
  Part part;
  part.path = path;
  std::string line;
  if (std::getline(in, line)) part.kind = kind_of_header(line);
  if (!part.kind)
    fail(path, 1, "not a shard file of cardan (its first line is not the header of a sweep, index,value,n,t,..., "
                  "nor of a scan, " + std::string(kScanHeader) + ")");
  const PartKind& kind = *part.kind;
  part.header = line;
  std::size_t fields = 1;
  for (char c : line) fields += c == ',';
  std::size_t lineno = 1;
  bool in_comments = true, ended = !in.eof();
  Shape shape;
  std::vector<std::size_t> sorted_units;   // of a shard.values line
  // Whether the part holds a unit: listed, or dealt to its shard (unit % N == I - 1).
  auto holds = [&](std::size_t unit) {
    if (kind.lists_units && part.provenance.get("shard.values"))
      return std::binary_search(sorted_units.begin(), sorted_units.end(), unit);
    return unit < part.total && unit % static_cast<std::size_t>(part.shard.count) == static_cast<std::size_t>(part.shard.index - 1);
  };
  std::vector<std::string_view> f;
  while (std::getline(in, line)) {
    ++lineno;
    ended = !in.eof();
    if (in_comments && io::read_csv_comment_line(line, part.provenance)) continue;
    if (in_comments) {
      in_comments = false;
      // A run whose units stopped early writes <out>.partial with this line: refused by it.
      if (const auto incomplete = part.provenance.get("incomplete"))
        fail(path, 0, "is incomplete: " + *incomplete + "; run it again (with a larger integrator.max_steps, if that was the cause)");
      const auto shard_text = part.provenance.get("shard");
      const auto listed = part.provenance.get("shard.values");
      if (sharded && (!shard_text || (kind.lists_units && !listed)))
        fail(path, lineno, std::string("not a shard: it records no `shard`") + (kind.lists_units ? " and `shard.values`" : ""));
      if (!sharded && shard_text) fail(path, lineno, "is shard " + *shard_text + " of a run, not the whole file: merge the shards first");
      try {
        shape = kind.shape(part.provenance);
      } catch (const Refusal& r) {
        fail(path, lineno, r.why);
      }
      part.total = shape.total;
      if (shard_text) {
        try {
          part.shard = runs::parse_shard(*shard_text);
        } catch (const std::exception&) {
          fail(path, lineno, "its shard line `" + *shard_text + "` is not I/N");
        }
      }
      if (kind.lists_units && listed) {
        const auto idx = parse_indices(*listed);
        if (!idx) fail(path, lineno, "its shard.values line `" + *listed + "` is not a list of indices");
        part.units = *idx;
        sorted_units = *idx;
        std::sort(sorted_units.begin(), sorted_units.end());
      }
    }
    if (line.empty()) fail(path, lineno, "empty line among the rows");
    f.clear();
    for (std::size_t i = 0, start = 0; i <= line.size(); ++i)
      if (i == line.size() || line[i] == ',') {
        f.emplace_back(line.data() + start, i - start);
        start = i + 1;
      }
    if (f.size() != fields)
      fail(path, lineno, "the row has " + std::to_string(f.size()) + " fields, the header " + std::to_string(fields) +
                             " (a truncated or damaged file)");
    for (std::size_t k = 0; k < f.size(); ++k) {
      const auto w = std::find_if(kind.words.begin(), kind.words.end(), [&](const auto& c) { return c.first == k; });
      if (w == kind.words.end()) {
        if (!parse_number(f[k])) fail(path, lineno, "field " + std::to_string(k + 1) + " `" + std::string(f[k]) + "` is not a number");
      } else if (std::find(w->second.begin(), w->second.end(), f[k]) == w->second.end()) {
        std::string choices;
        for (std::size_t i = 0; i < w->second.size(); ++i) (choices += i ? " or " : "") += w->second[i];
        fail(path, lineno, "field " + std::to_string(k + 1) + " `" + std::string(f[k]) + "` is not " + choices);
      }
    }
    std::size_t unit = 0;
    try {
      unit = kind.unit_of(f, shape);
    } catch (const Refusal& r) {
      fail(path, lineno, r.why);
    }
    if (!holds(unit))
      fail(path, lineno, "a row of " + kind.unit_name(unit, shape) + ", which the " +
                             (sharded ? "shard does not hold (" + (kind.lists_units ? "shard.values: " + join_indices(part.units)
                                                                                    : "shard " + part.shard.text() + " of " +
                                                                                          std::to_string(part.total) + " " +
                                                                                          std::string(kind.units)) +
                                            ")"
                                      : std::string("run does not have")));
    (part.rows[unit] += line) += '\n';
    ++part.counts[unit];
  }
  if (in_comments) fail(path, lineno, "no rows and no shard lines after the header (an empty or cut file)");
  if (!ended) fail(path, lineno, "the last row does not end its line (a cut file)");
  if (!kind.lists_units || !part.provenance.get("shard.values")) {
    // The shard's units follow from I/N; a file claiming more than it has rows for is refused
    // here, at its first unit without rows, before the list is made (its size is the claim's).
    const std::size_t first = static_cast<std::size_t>(part.shard.index - 1), step = static_cast<std::size_t>(part.shard.count);
    const std::size_t held = part.total > first ? (part.total - first + step - 1) / step : 0;
    if (shape.rows_per_unit && held > part.counts.size())
      for (std::size_t unit = first; unit < part.total; unit += step)
        if (!part.counts.count(unit))
          fail(path, 0, kind.unit_name(unit, shape) + " has 0 " + std::string(kind.rows) + ", the scene asks for " +
                            std::to_string(*shape.rows_per_unit) + " (a run that stopped early, or a cut file)");
    part.units = runs::shard_values(part.total, part.shard);
  }
  part.shape = std::make_shared<const Shape>(std::move(shape));
  return part;
}

void check_part(std::istream& in, const std::filesystem::path& name) { (void)read_part(in, name); }

namespace {

// Every unit of the run in exactly one part, with the rows the run writes; the owner of each.
std::map<std::size_t, const Part*> coverage(const std::vector<Part>& parts, const std::string& where) {
  const Part& first = parts.front();
  const PartKind& kind = *first.kind;
  const Shape& shape = *first.shape;
  std::map<std::size_t, const Part*> owner;
  for (const Part& p : parts) {
    for (std::size_t unit : p.units) {
      if (unit >= p.total)
        fail(p.path, 0, std::string(kind.unit) + " " + std::to_string(unit) + " is beyond the " + std::string(kind.name) +
                            "'s " + std::to_string(p.total));
      if (auto [it, fresh] = owner.emplace(unit, &p); !fresh)
        fail(p.path, 0, it->second->path == p.path ? std::string("given twice")
                                                   : kind.unit_name(unit, shape) + " is in " + it->second->path.string() + " too");
      const auto c = p.counts.find(unit);
      const std::int64_t got = c == p.counts.end() ? 0 : c->second;
      if (shape.rows_per_unit && got != *shape.rows_per_unit)
        fail(p.path, 0, kind.unit_name(unit, shape) + " has " + std::to_string(got) + " " + std::string(kind.rows) +
                            ", the scene asks for " + std::to_string(*shape.rows_per_unit) +
                            " (a run that stopped early, or a cut file)");
    }
  }
  if (owner.size() != first.total) {
    std::vector<std::size_t> missing;
    for (std::size_t i = 0; i < first.total; ++i)
      if (!owner.count(i)) missing.push_back(i);
    std::string shards;
    for (int k = 1; k <= first.shard.count; ++k) {
      bool have = false;
      for (const Part& p : parts) have |= p.shard.index == k;
      if (!have) shards += " " + std::to_string(k) + "/" + std::to_string(first.shard.count);
    }
    throw std::runtime_error("merge: " + std::string(kind.units) + " missing from " + where + ":" + unit_list(missing) +
                             (shards.empty() ? "" : " (run shard" + shards + ")"));
  }
  return owner;
}

}  // namespace

void check_complete(const Part& part) { (void)coverage({part}, "the file " + part.path.string()); }

void merge_parts(const std::filesystem::path& out, const std::vector<std::filesystem::path>& paths) {
  if (paths.empty()) throw std::runtime_error("merge: no parts given");
  std::vector<Part> parts;
  for (const auto& p : paths) parts.push_back(read_file(p));
  const Part& first = parts.front();
  const PartKind& kind = *first.kind;
  for (const Part& p : parts) {
    if (p.kind != first.kind)
      fail(p.path, 1, "is a " + std::string(p.kind->name) + " file, " + first.path.string() + " a " + std::string(kind.name) + " file");
    if (p.header != first.header) fail(p.path, 1, "its header differs from " + first.path.string() + "'s");
    for (std::string_view key : kind.same) {
      const auto a = first.provenance.get(key), b = p.provenance.get(key);
      if (a == b) continue;
      std::string why = "comes from another run than " + first.path.string() + ": its `" + std::string(key) + "` is " +
                        b.value_or("(none)") + ", not " + a.value_or("(none)");
      if (key == "cardan") why += " (another cardan build)";
      if (key == "fingerprint") {
        // Name the scene values that differ, as --resume does, rather than two hashes alone.
        std::vector<std::string> diff;
        for (std::string& d : io::differences(first.provenance, p.provenance))
          if (d.rfind("shard", 0) != 0) diff.push_back(std::move(d));  // shards differ in these by design
        for (std::size_t k = 0; k < diff.size() && k < 12; ++k) why += "\n  " + diff[k];
        if (diff.size() > 12) why += "\n  ... and " + std::to_string(diff.size() - 12) + " more";
      }
      fail(p.path, 0, why);
    }
    if (p.shard.count != first.shard.count)
      fail(p.path, 0, "is shard " + p.shard.text() + ", the others are of " + std::to_string(first.shard.count));
    const std::vector<std::size_t> expect = runs::shard_values(p.total, p.shard);
    if (p.units != expect)
      fail(p.path, 0, "shard " + p.shard.text() + " of " + std::to_string(p.total) + " " + std::string(kind.units) + " holds " +
                          join_indices(expect) + ", this file says " + join_indices(p.units));
  }
  const std::map<std::size_t, const Part*> owner = coverage(parts, "the parts");
  io::Provenance merged = first.provenance;
  std::erase_if(merged.fields, [](const auto& f) { return f.first == "shard" || f.first == "shard.values"; });
  io::AtomicFile file(out);
  file.stream() << first.header << '\n' << io::csv_comment_lines(merged);
  for (const auto& [unit, part] : owner) {
    const auto r = part->rows.find(unit);
    if (r != part->rows.end()) file.stream() << r->second;
  }
  file.commit();
}

}  // namespace cardan::output
