#include "output/scan_csv.hpp"

#include <algorithm>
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

void append_scan_row(std::string& line, const runs::ScanCell& c) {
  line += std::to_string(c.ix);
  (line += ',') += std::to_string(c.iy);
  (line += ',') += format_double(c.x);
  (line += ',') += format_double(c.y);
  (line += ',') += format_double(c.value);
  (line += ',') += c.chaotic ? "chaotic" : "regular";
  (line += ',') += format_double(c.time);
  (line += ',') += std::to_string(c.evaluations);
  line += '\n';
}

void write_scan_csv(std::ostream& out, const io::Provenance& provenance, const std::vector<runs::ScanCell>& cells) {
  out << "ix,iy,x,y,indicator,verdict,time,evaluations\n" << io::csv_comment_lines(provenance);
  std::string lines;
  for (const runs::ScanCell& c : cells) {
    append_scan_row(lines, c);
    if (lines.size() >= 1 << 16) out << lines, lines.clear();
  }
  out << lines;
}

ScanFile read_scan_csv(const std::filesystem::path& path) {
  ScanFile file;
  try {
    // As merge reads a whole file, its refusals without merge's prefix; the cells as they come.
    const std::unique_ptr<PartReader> part = PartReader::open(path, false);
    // Room for the cells the record claims, as far as the file can hold them (a row is 16
    // bytes or more): a million cells would otherwise be copied some 20 times as they grow.
    if (part->is_scan()) file.cells.reserve(std::min<std::uintmax_t>(part->total(), std::filesystem::file_size(path) / 16));
    while (part->next())
      if (part->is_scan()) file.cells.push_back(part->cell());
    check_complete(*part);
    if (!part->is_scan())
      throw std::runtime_error(path.string() + ": not a scan file (it is a sweep's; `cardan scan` writes scan files)");
    file.provenance = part->provenance();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    throw std::runtime_error(m.rfind("merge: ", 0) == 0 ? m.substr(7) : m);
  }
  const auto threshold = file.provenance.get("scan.threshold");
  double parsed = 0;
  const bool number = threshold && std::from_chars(threshold->data(), threshold->data() + threshold->size(), parsed).ec == std::errc();
  if (!number || format_double(parsed) != *threshold)
    throw std::runtime_error(path.string() + ": records no scan.threshold, or one that is not a number");
  file.threshold = parsed;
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
