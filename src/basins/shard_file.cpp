#include "basins/shard_file.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "runs/runs.hpp"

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

ShardPart read_shard(const std::filesystem::path& path, const io::Json& doc) {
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
  const runs::Shard first = runs::parse_shard(parts[0].shard);
  const std::size_t total = parts[0].total_cells;
  std::vector<Settled> cells(total);
  std::vector<const ShardPart*> holder(total, nullptr);
  std::set<int> shards;
  for (const ShardPart& p : parts) {
    const runs::Shard s = runs::parse_shard(p.shard);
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
    for (std::size_t k = 0; k < p.cells.size(); ++k) {
      holder[p.cells[k]] = &p;
      cells[p.cells[k]] = p.settled[k];
    }
  }
  std::string missing;
  for (int i = 1; i <= first.count; ++i)
    if (!shards.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(first.count);
  if (!missing.empty()) throw std::runtime_error("--merge: shards missing: " + missing + " (run them with --shard, then merge again)");
  return cells;
}

}  // namespace cardan::basins
