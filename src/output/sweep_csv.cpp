#include "output/sweep_csv.hpp"

#include <charconv>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/format.hpp"
#include "scene/canonical.hpp"

namespace cardan::output {

namespace {

std::string join_indices(const std::vector<std::size_t>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(v[i]);
  }
  return s;
}

std::string join_values(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ',';
    s += format_double(v[i]);
  }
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

// Whether `field` is a whole decimal number (what format_double writes, or an integer).
bool is_number(std::string_view field) {
  if (field.empty()) return false;
  double v = 0;
  const auto [p, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  return ec == std::errc() && p == field.data() + field.size();
}

// One part as merge reads it: rows checked, values and shard lines parsed.
struct SweepPart {
  std::filesystem::path path;
  std::string header;
  io::Provenance provenance;
  runs::Shard shard;
  std::vector<std::size_t> indices;
  std::map<std::size_t, std::string> rows;   // value index -> its rows
  std::map<std::size_t, std::int64_t> counts;
};
using Part = SweepPart;

[[noreturn]] void fail(const std::filesystem::path& f, std::size_t line, const std::string& why) {
  throw std::runtime_error("merge: " + f.string() + (line ? ":" + std::to_string(line) : "") + ": " + why);
}

SweepPart read_sweep_part(std::istream& in, const std::filesystem::path& path) {
  Part part;
  part.path = path;
  std::string line;
  if (!std::getline(in, line) || line.rfind("index,value,n,t", 0) != 0)
    fail(path, 1, "not a sweep file of cardan (its first line is not the header index,value,n,t,...)");
  part.header = line;
  std::size_t fields = 1;
  for (char c : line) fields += c == ',';
  std::size_t lineno = 1;
  bool in_comments = true;
  std::vector<std::size_t> declared;
  std::optional<std::string> shard_text, shard_values;
  while (std::getline(in, line)) {
    ++lineno;
    if (in_comments && io::read_csv_comment_line(line, part.provenance)) continue;
    if (in_comments) {
      in_comments = false;
      shard_text = part.provenance.get("shard");
      shard_values = part.provenance.get("shard.values");
      if (!shard_text || !shard_values) fail(path, lineno, "not a shard: it records no `shard` and `shard.values`");
      try {
        part.shard = runs::parse_shard(*shard_text);
      } catch (const std::exception&) {
        fail(path, lineno, "its shard line `" + *shard_text + "` is not I/N");
      }
      const auto idx = parse_indices(*shard_values);
      if (!idx) fail(path, lineno, "its shard.values line `" + *shard_values + "` is not a list of indices");
      part.indices = *idx;
    }
    if (line.empty()) fail(path, lineno, "empty line among the rows");
    std::size_t n = 1, start = 0;
    std::vector<std::string_view> f;
    for (std::size_t i = 0; i <= line.size(); ++i)
      if (i == line.size() || line[i] == ',') {
        f.emplace_back(line.data() + start, i - start);
        start = i + 1;
      }
    n = f.size();
    if (n != fields)
      fail(path, lineno, "the row has " + std::to_string(n) + " fields, the header " + std::to_string(fields) +
                             " (a truncated or damaged file)");
    for (std::size_t k = 0; k < n; ++k)
      if (!is_number(f[k])) fail(path, lineno, "field " + std::to_string(k + 1) + " `" + std::string(f[k]) + "` is not a number");
    std::size_t idx = 0;
    const auto [p, ec] = std::from_chars(f[0].data(), f[0].data() + f[0].size(), idx);
    if (ec != std::errc() || p != f[0].data() + f[0].size())
      fail(path, lineno, "the index `" + std::string(f[0]) + "` is not a value index");
    if (std::find(part.indices.begin(), part.indices.end(), idx) == part.indices.end())
      fail(path, lineno, "a row of value " + std::to_string(idx) + ", which the shard does not hold (shard.values: " +
                             join_indices(part.indices) + ")");
    (part.rows[idx] += line) += '\n';
    ++part.counts[idx];
  }
  if (in_comments) fail(path, lineno, "no rows and no shard lines after the header (an empty or cut file)");
  return part;
}

Part read_part(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot read it");
  return read_sweep_part(in, path);
}

}  // namespace

void check_sweep_part(std::istream& in, const std::filesystem::path& name) { (void)read_sweep_part(in, name); }

io::Provenance sweep_provenance(const SceneSpec& scene, const runs::Shard& shard, const std::vector<std::size_t>& indices) {
  io::Provenance p = scene_provenance(scene);
  p.set("sweep.key", scene.sweep->key);
  p.set("sweep.values", join_values(scene.sweep->values));
  if (scene.poincare && scene.poincare->kind == MapKind::strobe)
    p.set("sweep.points", std::to_string(scene.poincare->periods - scene.poincare->transient));
  if (shard.count > 1) {
    p.set("shard", shard.text());
    p.set("shard.values", join_indices(indices));
  }
  return p;
}

void write_sweep_csv(std::ostream& out, const SceneSpec& scene, const io::Provenance& provenance,
                     const std::vector<runs::Record>& records) {
  out << "index,value,n,t";
  for (const auto& c : state_columns(scene.model.links.size())) out << ',' << c;
  out << '\n' << io::csv_comment_lines(provenance);
  std::string line;
  for (const runs::Record& r : records) {
    const std::string prefix = std::to_string(r.index) + ',' + format_double(r.value);
    for (std::int64_t i = 0; i < r.map.count(); ++i) {
      const auto row = r.map.row(i);
      line = prefix;
      line += ',' + std::to_string(static_cast<std::int64_t>(row[0]));
      for (std::size_t c = 1; c < row.size(); ++c) (line += ',') += format_double(row[c]);
      line += '\n';
      out << line;
    }
  }
}

void merge_sweep_parts(const std::filesystem::path& out, const std::vector<std::filesystem::path>& paths) {
  if (paths.empty()) throw std::runtime_error("merge: no parts given");
  std::vector<Part> parts;
  for (const auto& p : paths) parts.push_back(read_part(p));
  const Part& first = parts.front();
  const auto values_text = first.provenance.get("sweep.values");
  if (!values_text) fail(first.path, 0, "records no sweep.values (not a sweep shard of this cardan)");
  std::size_t total = 1;
  for (char c : *values_text) total += c == ',';
  for (const Part& p : parts) {
    if (p.header != first.header) fail(p.path, 1, "its header differs from " + first.path.string() + "'s");
    for (const char* key : {"cardan", "fingerprint", "sweep.key", "sweep.values", "sweep.points"}) {
      const auto a = first.provenance.get(key), b = p.provenance.get(key);
      if (a != b)
        fail(p.path, 0, "comes from another run than " + first.path.string() + ": its `" + key + "` is " +
                            b.value_or("(none)") + ", not " + a.value_or("(none)") +
                            (std::string(key) == "cardan" ? " (another cardan build)" : ""));
    }
    if (p.shard.count != first.shard.count)
      fail(p.path, 0, "is shard " + p.shard.text() + ", the others are of " + std::to_string(first.shard.count));
    const std::vector<std::size_t> expect = runs::shard_values(total, p.shard);
    if (p.indices != expect)
      fail(p.path, 0, "shard " + p.shard.text() + " of " + std::to_string(total) + " values holds " + join_indices(expect) +
                          ", this file says " + join_indices(p.indices));
  }
  std::optional<std::int64_t> points;
  if (const auto pt = first.provenance.get("sweep.points")) points = std::stoll(*pt);
  std::map<std::size_t, const Part*> owner;
  for (const Part& p : parts) {
    for (std::size_t idx : p.indices) {
      if (idx >= total) fail(p.path, 0, "value " + std::to_string(idx) + " is beyond the sweep's " + std::to_string(total));
      if (auto [it, fresh] = owner.emplace(idx, &p); !fresh)
        fail(p.path, 0, "value " + std::to_string(idx) + " is in " + it->second->path.string() + " too");
      const auto c = p.counts.find(idx);
      const std::int64_t got = c == p.counts.end() ? 0 : c->second;
      if (points && got != *points)
        fail(p.path, 0, "value " + std::to_string(idx) + " has " + std::to_string(got) + " points, the scene asks for " +
                            std::to_string(*points) + " (a run that stopped early, or a cut file)");
    }
  }
  if (owner.size() != total) {
    std::string missing;
    for (std::size_t i = 0; i < total; ++i)
      if (!owner.count(i)) missing += " " + std::to_string(i);
    std::string shards;
    for (int k = 1; k <= first.shard.count; ++k) {
      bool have = false;
      for (const Part& p : parts) have |= p.shard.index == k;
      if (!have) shards += " " + std::to_string(k) + "/" + std::to_string(first.shard.count);
    }
    throw std::runtime_error("merge: values missing from the parts:" + missing + " (run shard" + shards + ")");
  }
  io::Provenance merged = first.provenance;
  std::erase_if(merged.fields, [](const auto& f) { return f.first == "shard" || f.first == "shard.values"; });
  io::AtomicFile file(out);
  file.stream() << first.header << '\n' << io::csv_comment_lines(merged);
  for (const auto& [idx, part] : owner) {
    const auto r = part->rows.find(idx);
    if (r != part->rows.end()) file.stream() << r->second;
  }
  file.commit();
}

}  // namespace cardan::output
