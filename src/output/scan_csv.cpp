#include "output/scan_csv.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/format.hpp"
#include "output/merge.hpp"
#include "scene/canonical.hpp"

namespace cardan::output {

namespace {

std::string join_values(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) (s += i ? "," : "") += format_double(v[i]);
  return s;
}

double to_double(std::string_view s) {
  double v = 0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

// The fields of one row (checked by the part reader).
std::vector<std::string_view> fields(std::string_view line) {
  std::vector<std::string_view> f;
  for (std::size_t i = 0, start = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      f.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  return f;
}

// A whole file as merge reads a part: its refusals without merge's prefix.
Part read_whole(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read the scan file");
  try {
    Part part = read_part(in, path, false);
    check_complete(part);
    return part;
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    throw std::runtime_error(m.rfind("merge: ", 0) == 0 ? m.substr(7) : m);
  }
}

}  // namespace

io::Provenance scan_provenance(const SceneSpec& scene, double threshold, const runs::Shard& shard) {
  const ScanSpec& s = *scene.scan;
  io::Provenance p = scene_provenance(scene);
  p.set("scan.indicator", std::string(name_of(s.indicator, indicator_names)));
  p.set("scan.periods", std::to_string(s.periods));
  p.set("scan.transient", std::to_string(s.transient));
  p.set("scan.threshold", format_double(threshold));
  p.set("scan.x.key", s.x.key);
  p.set("scan.x.values", join_values(s.x.values));
  p.set("scan.y.key", s.y.key);
  p.set("scan.y.values", join_values(s.y.values));
  p.set("scan.fingerprint", fingerprint(scan_lines(scene)));
  if (shard.count > 1) p.set("shard", shard.text());
  return p;
}

void write_scan_csv(std::ostream& out, const io::Provenance& provenance, const std::vector<runs::ScanCell>& cells) {
  out << "ix,iy,x,y,indicator,verdict,time,evaluations\n" << io::csv_comment_lines(provenance);
  std::string line;
  for (const runs::ScanCell& c : cells) {
    line = std::to_string(c.ix);
    (line += ',') += std::to_string(c.iy);
    (line += ',') += format_double(c.x);
    (line += ',') += format_double(c.y);
    (line += ',') += format_double(c.value);
    (line += ',') += c.chaotic ? "chaotic" : "regular";
    (line += ',') += format_double(c.time);
    (line += ',') += std::to_string(c.evaluations);
    line += '\n';
    out << line;
  }
}

ScanFile read_scan_csv(const std::filesystem::path& path) {
  const Part part = read_whole(path);
  if (part.header != "ix,iy,x,y,indicator,verdict,time,evaluations")
    throw std::runtime_error(path.string() + ": not a scan file (it is a sweep's; `cardan scan` writes scan files)");
  ScanFile file;
  file.provenance = part.provenance;
  const auto threshold = part.provenance.get("scan.threshold");
  const auto parsed = threshold ? std::optional<double>(to_double(*threshold)) : std::nullopt;
  if (!parsed || format_double(*parsed) != *threshold)
    throw std::runtime_error(path.string() + ": records no scan.threshold, or one that is not a number");
  file.threshold = *parsed;
  for (const auto& [c, text] : part.rows) {
    const std::vector<std::string_view> f = fields(std::string_view(text).substr(0, text.size() - 1));
    runs::ScanCell cell;
    cell.ix = static_cast<std::size_t>(to_double(f[0]));
    cell.iy = static_cast<std::size_t>(to_double(f[1]));
    cell.x = to_double(f[2]);
    cell.y = to_double(f[3]);
    cell.value = to_double(f[4]);
    cell.chaotic = f[5] == "chaotic";
    cell.time = to_double(f[6]);
    cell.evaluations = static_cast<std::int64_t>(to_double(f[7]));
    file.cells.push_back(cell);
  }
  return file;
}

ScanFile read_scene_scan(const SceneSpec& scene, const std::filesystem::path& path) {
  ScanFile file = read_scan_csv(path);
  const std::string want = fingerprint(scan_lines(scene));
  const auto have = file.provenance.get("scan.fingerprint");
  if (have == want) return file;
  io::Provenance mine, theirs;
  mine.resolved = scan_lines(scene);
  for (const std::string& l : file.provenance.resolved)
    if (decides_scan(l)) theirs.resolved.push_back(l);
  std::ostringstream why;
  why << path.string() << ": the scan in it is not this scene's [scan]: its scan.fingerprint is "
      << have.value_or("(none)") << ", the scene's " << want;
  const std::vector<std::string> diff = io::differences(theirs, mine);
  if (!diff.empty()) why << "; the file -> the scene:";
  for (const std::string& d : diff) why << "\n  " << d;
  why << "\n  run `cardan scan` on this scene again, or draw the file from the scene it was made of";
  throw std::runtime_error(why.str());
}

}  // namespace cardan::output
