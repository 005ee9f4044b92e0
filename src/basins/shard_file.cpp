#include "basins/shard_file.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include <fstream>
#include <iterator>

#include "io/format.hpp"
#include "runs/runs.hpp"
#include "scene/canonical.hpp"

namespace cardan::basins {

namespace {

// A double that reads back exactly: JSON numbers, and the non-finite ones as strings.
io::Json exact(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

double number_of(const io::Json& j, const std::string& where) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw std::runtime_error(where + ": not a number");
}

template <class Int>
Int integer_of(const io::Json& j, const std::string& where) {
  if (!j.is_number_integer() || (std::is_unsigned_v<Int> && j.get<long long>() < 0))
    throw std::runtime_error(where + ": not a non-negative integer");
  return j.get<Int>();
}

}  // namespace

namespace {

// The strobe phase the scene's map samples at (strobe_map.hpp): [poincare] decides it, and
// scan_lines does not hold it.
std::string phase_text(const SceneSpec& scene) {
  return format_number(scene.poincare && scene.poincare->kind == MapKind::strobe ? scene.poincare->phase : 0.0);
}

}  // namespace

io::Provenance attractors_provenance(const SceneSpec& spec, const BasinSettings& settings) {
  const SettleSettings& st = settings.settle;
  io::Provenance provenance = scene_provenance(spec);
  provenance.set("command", "attractors");
  provenance.set("attractors.settings", "transient " + std::to_string(st.transient) + ", periods " + std::to_string(st.periods) +
                                            ", max_period " + std::to_string(st.max_period) + ", cycles " +
                                            std::to_string(st.cycles) + ", tol " + format_number(st.tol) + ", window " +
                                            std::to_string(st.window) + ", indicator_periods " +
                                            std::to_string(st.indicator_periods) + ", match_tol " +
                                            format_number(settings.match_tol));
  if (settings.monte_carlo > 0)
    provenance.set("attractors.monte_carlo", std::to_string(settings.monte_carlo) + " samples, seed " + std::to_string(settings.seed));
  provenance.set("attractors.phase", phase_text(spec));
  if (settings.uncertainty)
    provenance.set("attractors.uncertainty", std::to_string(settings.uncertainty->pairs) + " pairs per epsilon, seed " +
                                                 std::to_string(settings.seed));
  if (settings.confirm_periods > 0) provenance.set("attractors.confirm", std::to_string(settings.confirm_periods) + " periods");
  return provenance;
}

void check_same_plane(const std::string& file, const io::Provenance& theirs, const SceneSpec& scene,
                      const BasinSettings& settings, bool same_build) {
  const io::Provenance mine = attractors_provenance(scene, settings);
  std::vector<std::string> why;
  if (same_build && theirs.version != mine.version)
    why.push_back("cardan: " + theirs.version + " -> " + mine.version + " (another build: its numbers may differ in the last bits)");
  std::vector<std::string> have;
  for (const std::string& l : theirs.resolved)
    if (decides_scan(l)) have.push_back(l);
  io::Provenance a, b;
  a.resolved = have;
  b.resolved = scan_lines(scene);
  for (const std::string& d : io::differences(a, b)) why.push_back(d);
  for (const char* key : {"attractors.phase", "attractors.settings"})
    if (theirs.get(key) != mine.get(key))
      why.push_back(std::string(key) + ": " + theirs.get(key).value_or("(none)") + " -> " + mine.get(key).value_or("(none)"));
  if (why.empty()) return;
  std::string text = file + ": comes from another plane of starts or other settings than this run (the file -> this run):";
  for (const std::string& w : why) text += "\n  " + w;
  throw std::runtime_error(text + "\n  run `cardan attractors` for this scene and these options again");
}

BasinResult read_attractors(const std::filesystem::path& path, const SceneSpec& scene, const BasinSettings& settings) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(file + ": cannot be read (`cardan attractors SCENE --json " + file + "` writes it)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  io::Json doc;
  try {
    doc = io::Json::parse(text);
  } catch (const io::Json::exception& e) {
    throw std::runtime_error(file + ": not JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("provenance") || !doc.contains("attractors") || !doc.contains("grid"))
    throw std::runtime_error(file + ": not the JSON of `cardan attractors` (no attractors, grid and provenance)");
  io::Provenance theirs;
  try {
    theirs = io::from_json(doc["provenance"]);
  } catch (const std::exception& e) {
    throw std::runtime_error(file + ": provenance: " + e.what());
  }
  check_same_plane(file, theirs, scene, settings, false);
  const std::vector<std::string> names = state_columns(scene.model.links.size());
  BasinResult r;
  r.nx = scene.scan->x.values.size();
  r.ny = scene.scan->y.values.size();
  try {
    for (const io::Json& j : doc["attractors"]) {
      Attractor a;
      a.id = j.at("id").get<int>();
      const auto k = std::find(attractor_kind_names.begin(), attractor_kind_names.end(), j.at("kind").get<std::string>());
      if (k == attractor_kind_names.end()) throw std::runtime_error("attractor " + std::to_string(a.id) + ": unknown kind");
      a.kind = static_cast<AttractorKind>(k - attractor_kind_names.begin());
      a.period = j.at("period").is_null() ? 0 : j.at("period").get<int>();
      a.width = static_cast<int>(names.size());
      for (const std::string& n : names) a.point.push_back(j.at("point").at(n).is_null() ? std::nan("") : j.at("point").at(n).get<double>());
      if (a.period > 1)
        for (const io::Json& p : j.at("orbit"))
          for (const std::string& n : names) a.points.push_back(p.at(n).get<double>());
      else if (a.period == 1)
        a.points = a.point;
      if (a.id != static_cast<int>(r.attractors.size())) throw std::runtime_error("the attractors' ids are not 0, 1, 2, ...");
      r.attractors.push_back(std::move(a));
    }
    const io::Json& labels = doc["grid"].at("labels");
    if (labels.size() != r.nx * r.ny)
      throw std::runtime_error("grid.labels has " + std::to_string(labels.size()) + " cells, the plane " + std::to_string(r.nx * r.ny));
    r.cell_counts.assign(r.attractors.size(), 0);
    for (std::size_t c = 0; c < labels.size(); ++c) {
      Start s;
      s.x = scene.scan->x.values[c % r.nx];
      s.y = scene.scan->y.values[c / r.nx];
      s.label = labels[c].get<int>();
      if (s.label < 0 || static_cast<std::size_t>(s.label) >= r.attractors.size())
        throw std::runtime_error("grid.labels[" + std::to_string(c) + "] names no attractor");
      ++r.cell_counts[static_cast<std::size_t>(s.label)];
      r.cells.push_back(s);
    }
  } catch (const io::Json::exception& e) {
    throw std::runtime_error(file + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
  return r;
}

io::Json shard_document(const std::string& shard, std::size_t total_cells, const std::vector<std::size_t>& cells,
                        const std::vector<Settled>& settled) {
  io::Json doc;
  doc["shard"] = shard;
  doc["cells"] = total_cells;
  io::Json list = io::Json::array();
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const Settled& s = settled[k];
    io::Json j;
    j["cell"] = cells[k];
    j["kind"] = std::string(name_of(s.kind, attractor_kind_names));
    j["period"] = s.period;
    j["width"] = s.width;
    io::Json points = io::Json::array();
    for (double x : s.points) points.push_back(exact(x));
    j["points"] = std::move(points);
    j["residual"] = exact(s.residual);
    j["periods"] = s.periods;
    j["megno"] = exact(s.megno);
    j["exponent"] = exact(s.exponent);
    j["evaluations"] = s.evaluations;
    list.push_back(std::move(j));
  }
  doc["settled"] = std::move(list);
  return doc;
}

ShardPart read_shard(const std::filesystem::path& path, const io::Json& doc, int width) {
  ShardPart part;
  part.path = path;
  const std::string file = path.string();
  if (!doc.is_object() || !doc.contains("shard") || !doc["shard"].is_string() || !doc.contains("settled") ||
      !doc["settled"].is_array())
    throw std::runtime_error(file + ": not a shard of `cardan attractors --shard` (no \"shard\" and \"settled\")");
  part.shard = doc["shard"].get<std::string>();
  part.total_cells = integer_of<std::size_t>(doc.value("cells", io::Json()), file + ": \"cells\"");
  for (std::size_t i = 0; i < doc["settled"].size(); ++i) {
    const io::Json& j = doc["settled"][i];
    const std::string where = file + ": settled[" + std::to_string(i) + "]";
    if (!j.is_object()) throw std::runtime_error(where + ": not an object");
    auto field = [&](const char* key) -> const io::Json& {
      if (!j.contains(key)) throw std::runtime_error(where + ": has no \"" + std::string(key) + "\"");
      return j[key];
    };
    Settled s;
    const std::size_t cell = integer_of<std::size_t>(field("cell"), where + ".cell");
    if (cell >= part.total_cells)
      throw std::runtime_error(where + ".cell: " + std::to_string(cell) + " is beyond the plane's " +
                               std::to_string(part.total_cells) + " cells");
    const io::Json& kind = field("kind");
    const auto k = kind.is_string() ? std::find(attractor_kind_names.begin(), attractor_kind_names.end(), kind.get<std::string>())
                                    : attractor_kind_names.end();
    if (k == attractor_kind_names.end()) throw std::runtime_error(where + ".kind: not an attractor kind");
    s.kind = static_cast<AttractorKind>(k - attractor_kind_names.begin());
    s.period = integer_of<int>(field("period"), where + ".period");
    s.width = integer_of<int>(field("width"), where + ".width");
    if (s.width != width)
      throw std::runtime_error(where + ".width: " + std::to_string(s.width) + ", the scene's state has " + std::to_string(width) + " entries");
    if (s.period < 0 || s.period > 64) throw std::runtime_error(where + ".period: " + std::to_string(s.period) + " is not 0 .. 64");
    const io::Json& points = field("points");
    if (!points.is_array() || s.width <= 0 || points.size() % static_cast<std::size_t>(s.width) != 0 || points.empty())
      throw std::runtime_error(where + ".points: not a whole number of states of width " + std::to_string(s.width));
    for (std::size_t p = 0; p < points.size(); ++p)
      s.points.push_back(number_of(points[p], where + ".points[" + std::to_string(p) + "]"));
    s.residual = number_of(field("residual"), where + ".residual");
    s.periods = integer_of<std::int64_t>(field("periods"), where + ".periods");
    s.megno = number_of(field("megno"), where + ".megno");
    s.exponent = number_of(field("exponent"), where + ".exponent");
    s.evaluations = integer_of<std::int64_t>(field("evaluations"), where + ".evaluations");
    part.cells.push_back(cell);
    part.settled.push_back(std::move(s));
  }
  return part;
}

std::vector<Settled> merge_shards(const std::vector<ShardPart>& parts) {
  if (parts.empty()) throw std::runtime_error("--merge: no parts");
  // The part's "shard" text, naming the file when it is not I/N.
  auto shard_of = [](const ShardPart& p) {
    try {
      return runs::parse_shard(p.shard);
    } catch (const std::invalid_argument&) {
      throw std::runtime_error(p.path.string() + ": \"shard\" is \"" + p.shard + "\", not I/N");
    }
  };
  const runs::Shard first = shard_of(parts[0]);
  if (static_cast<std::size_t>(first.count) > parts[0].total_cells)
    throw std::runtime_error(parts[0].path.string() + ": is shard " + parts[0].shard + " of a plane of " +
                             std::to_string(parts[0].total_cells) + " cells: more shards than cells");
  const std::size_t total = parts[0].total_cells;
  std::vector<Settled> cells(total);
  std::set<int> shards;
  for (const ShardPart& p : parts) {
    const runs::Shard s = shard_of(p);
    if (s.count != first.count)
      throw std::runtime_error(p.path.string() + ": is shard " + p.shard + ", " + parts[0].path.string() + " shard " +
                               parts[0].shard + ": the parts come from runs of different shard counts");
    if (p.total_cells != total)
      throw std::runtime_error(p.path.string() + ": holds cells of a plane of " + std::to_string(p.total_cells) + ", " +
                               parts[0].path.string() + " of " + std::to_string(total));
    if (!shards.insert(s.index).second) throw std::runtime_error(p.path.string() + ": shard " + p.shard + " is given twice");
    const std::vector<std::size_t> expected = runs::shard_values(total, s);
    if (p.cells != expected)
      throw std::runtime_error(p.path.string() + ": holds " + std::to_string(p.cells.size()) + " cells, shard " + p.shard +
                               " of " + std::to_string(total) + " has " + std::to_string(expected.size()) +
                               " (a run that stopped early, or an edited file)");
    for (std::size_t k = 0; k < p.cells.size(); ++k) cells[p.cells[k]] = p.settled[k];
  }
  std::string missing;
  for (int i = 1; i <= first.count; ++i)
    if (!shards.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(first.count);
  if (!missing.empty()) throw std::runtime_error("--merge: shards missing: " + missing + " (run them with --shard, then merge again)");
  return cells;
}

}  // namespace cardan::basins
