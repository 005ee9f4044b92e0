#include "output/sweep_csv.hpp"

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

}  // namespace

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

}  // namespace cardan::output
