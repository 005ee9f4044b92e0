// Scene text -> SceneSpec.
//
// Solid cylinder of mass m, radius r and length L, about its centre, axis 3 along the link:
//   I1 = I2 = m (3 r^2 + L^2) / 12,   I3 = m r^2 / 2.
// Any rigid body's principal inertias obey the triangle inequality I1 + I2 >= I3 (and its
// permutations); the paper's (0.005, 0.005, 33) does not, so it is a warning, not an error.
#include "scene/scene.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "scene/table_reader.hpp"

namespace cardan {

namespace {

// Parses the text and applies the overrides in order.
toml::table parse_document(std::string_view text, const std::string& file, const std::vector<std::string>& overrides) {
  toml::table doc;
  try {
    doc = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw SceneError(file, e.source().begin.line, e.source().begin.column, "", std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(doc, o);
  return doc;
}

// Names for scenes and outputs become file names: keep them to a portable set.
bool is_portable_name(std::string_view s, bool allow_dot) {
  if (s.empty() || s.front() == '.') return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || (allow_dot && c == '.');
    if (!ok) return false;
  }
  return true;
}

std::string triple(const std::array<double, 3>& v) {
  return "(" + format_number(v[0]) + ", " + format_number(v[1]) + ", " + format_number(v[2]) + ")";
}

// One [[model.link]] entry.
LinkSpec read_link(TableReader& r, std::vector<std::string>& warnings) {
  LinkSpec l;
  l.mass = r.required_number("mass", Range::positive());
  l.length = r.required_number("length", Range::positive());
  l.com = r.number("com", l.length / 2, Range::non_negative());
  l.radius = r.number("radius", l.radius, Range::positive());
  l.stiffness = r.number("stiffness", 0.0, Range::non_negative());
  l.damping = r.number("damping", 0.0, Range::non_negative());

  const toml::node* inertia = r.node("inertia");
  if (!inertia) {
    r.fail("inertia", "missing: give [I1, I2, I3] (kg m^2, about the centre of mass, axis 3 along the link) "
                      "or \"cylinder\"");
  } else if (inertia->is_string()) {
    r.optional_string("inertia", {"cylinder"});
    l.inertia_from_cylinder = true;
    const double transverse = l.mass * (3 * l.radius * l.radius + l.length * l.length) / 12;
    l.inertia = {transverse, transverse, l.mass * l.radius * l.radius / 2};
  } else if (inertia->is_array()) {
    const auto v = *r.optional_numbers("inertia", 3, Range::non_negative());
    l.inertia = {v[0], v[1], v[2]};
  } else {
    r.fail("inertia", "expected [I1, I2, I3] or \"cylinder\", got " + describe_type(*inertia));
  }

  const auto& I = l.inertia;
  static constexpr const char* names[3] = {"I1", "I2", "I3"};
  const double scale = I[0] + I[1] + I[2];
  for (int c = 0; c < 3; ++c) {
    const int a = (c + 1) % 3, b = (c + 2) % 3;
    if (I[a] + I[b] < I[c] - 1e-12 * scale) {
      warnings.push_back(r.message_at(
          "inertia", triple(I) + " breaks the triangle inequality " + names[std::min(a, b)] + " + " +
                         names[std::max(a, b)] + " >= " + names[c] +
                         " that every rigid body obeys. The paper's parameter set does this; against a solid "
                         "cylinder (I1 = I2 = m (3 r^2 + L^2) / 12, I3 = m r^2 / 2) its I1 and I3 look swapped "
                         "(MODEL.md, \"The paper's parameter set\"). The run uses these numbers as given; "
                         "inertia = \"cylinder\" computes a physical one."));
      break;
    }
  }
  if (I[0] == 0 && I[1] == 0 && I[2] == 0) {
    warnings.push_back(r.message_at("inertia", "zero inertia: a point mass. The mass matrix can become singular "
                                               "(e.g. at phi = +-90 degrees, where theta no longer moves the link); "
                                               "a run that gets there stops"));
  } else if (I[0] == 0 || I[1] == 0 || I[2] == 0) {
    std::string zeros;
    for (int c = 0; c < 3; ++c)
      if (I[c] == 0) zeros += std::string(zeros.empty() ? "" : ", ") + names[c];
    warnings.push_back(r.message_at("inertia", "inertia " + zeros + " is zero: the mass matrix can become "
                                               "singular (e.g. at phi = +-90 degrees); a run that gets there stops"));
  }
  if (l.com > l.length)
    warnings.push_back(r.message_at("com", "com (" + format_number(l.com) + ") is larger than length (" +
                                               format_number(l.length) + "): the centre of mass lies beyond the "
                                               "next joint"));
  r.finish();
  return l;
}

// [model] and its links.
ModelSpec read_model(TableReader& root, std::vector<std::string>& warnings) {
  ModelSpec m;
  auto r = root.table("model");
  if (!r) root.fail("model", "missing [model] table with at least one [[model.link]]");
  const std::string kinematics = r->string("kinematics", "gimbal", {"gimbal", "hooke"});
  m.kinematics = kinematics == "hooke" ? Kinematics::hooke : Kinematics::gimbal;
  m.gravity = r->number("gravity", m.gravity, Range::non_negative());
  m.omega = r->number("omega", m.omega);
  m.psi0 = r->number("psi0", m.psi0);
  m.dynamics = r->string("dynamics", m.dynamics, {"auto", "general", "closed_form"});
  auto links = r->tables("link");
  if (links.empty()) r->fail("link", "missing: at least one [[model.link]] table is required");
  for (auto& link : links) m.links.push_back(read_link(link, warnings));
  if (m.dynamics == "closed_form") {
    const auto& I = m.links[0].inertia;
    if (m.links.size() != 1 || m.kinematics != Kinematics::gimbal || I[0] != I[1])
      r->fail("dynamics", "\"closed_form\" (the corrected Eq. 5) needs one gimbal link with I1 = I2; use \"auto\" "
                          "or \"general\"");
  }
  r->finish();
  return m;
}

// [initial]: one entry per link.
InitialSpec read_initial(TableReader& root, std::size_t links) {
  InitialSpec s;
  auto r = root.table("initial");
  if (!r) root.fail("initial", "missing [initial] table: phi and theta (one angle per link, rad) are required");
  const std::string per_link = links == 1 ? "the model has 1 link" : "the model has " + std::to_string(links) + " links";
  auto read = [&](std::string_view key, bool required) {
    auto v = r->optional_numbers(key);
    if (!v) {
      if (required) r->fail(key, "missing: one value per link is required (" + per_link + ")");
      return std::vector<double>(links, 0.0);
    }
    if (v->size() != links)
      r->fail(key, "has " + std::to_string(v->size()) + (v->size() == 1 ? " entry" : " entries") +
                       " but " + per_link);
    return *v;
  };
  s.phi = read("phi", true);
  s.theta = read("theta", true);
  s.dphi = read("dphi", false);
  s.dtheta = read("dtheta", false);
  r->finish();
  return s;
}

IntegratorSpec read_integrator(TableReader& root) {
  IntegratorSpec s;
  auto r = root.table("integrator");
  if (!r) return s;
  s.method = r->string("method", s.method, integrator_methods);
  s.rtol = r->number("rtol", s.rtol, Range::positive());
  s.atol = r->number("atol", s.atol, Range::positive());
  s.dt = r->number("dt", s.dt, Range::positive());
  s.dt_min = r->number("dt_min", s.dt_min, Range::positive());
  s.max_steps = r->integer("max_steps", s.max_steps, Range::at_least(1));
  if (s.dt_min > s.dt)
    r->fail("dt_min", "must be <= integrator.dt (" + format_number(s.dt_min) + " > " + format_number(s.dt) + ")");
  r->finish();
  return s;
}

SimulationSpec read_simulation(TableReader& root) {
  SimulationSpec s;
  auto r = root.table("simulation");
  if (!r) return s;
  s.t_end = r->number("t_end", s.t_end, Range::positive());
  s.sample_dt = r->number("sample_dt", s.sample_dt, Range::positive());
  if (s.sample_dt > s.t_end)
    r->fail("sample_dt", "must be <= simulation.t_end (" + format_number(s.sample_dt) + " > " +
                             format_number(s.t_end) + ")");
  r->finish();
  return s;
}

std::optional<PoincareSpec> read_poincare(TableReader& root, const ModelSpec& model) {
  auto r = root.table("poincare");
  if (!r) return std::nullopt;
  PoincareSpec p;
  p.kind = r->string("kind", p.kind, {"strobe", "section"});
  p.periods = r->integer("periods", p.periods, Range::at_least(1));
  p.transient = r->integer("transient", p.transient, Range::non_negative());
  if (p.transient >= p.periods)
    r->fail("transient", "must be < poincare.periods (" + std::to_string(p.transient) +
                             " >= " + std::to_string(p.periods) + "): no points would be left");
  p.phase = r->number("phase", p.phase);
  const auto columns = state_columns(model.links.size());
  std::vector<std::string_view> names(columns.begin(), columns.end());
  p.section = r->optional_string("section", Choices(std::span<const std::string_view>(names))).value_or("");
  p.value = r->number("value", p.value);
  p.direction = r->string("direction", p.direction, {"up", "down", "both"});
  if (p.kind == "section" && p.section.empty())
    r->fail("section", "missing: kind = \"section\" needs the state column that crosses, e.g. \"dtheta1\"");
  if (model.omega == 0)
    r->fail("a Poincare map needs a driven model: its period is T = 2 pi / model.omega, and model.omega is 0");
  r->finish();
  return p;
}

// [sweep]: the key and its values; each value is checked by reading the scene with it.
std::optional<SweepSpec> read_sweep(TableReader& root) {
  auto r = root.table("sweep");
  if (!r) return std::nullopt;
  SweepSpec s;
  s.key = r->required_string("key");
  const bool has_list = r->has("values");
  const bool has_range = r->has("from") || r->has("to") || r->has("count");
  if (has_list && has_range) r->fail("values", "give either values = [...] or from/to/count, not both");
  if (has_list) {
    s.values = *r->optional_numbers("values");
    if (s.values.empty()) r->fail("values", "must not be empty");
  } else if (has_range) {
    const double from = r->required_number("from");
    const double to = r->required_number("to");
    const auto count_value = r->optional_integer("count", Range::at_least(2));
    if (!count_value) r->fail("count", "missing: the number of values, >= 2 (from and to are both included)");
    const auto count = static_cast<std::size_t>(*count_value);
    for (std::size_t i = 0; i < count; ++i)
      s.values.push_back(i + 1 == count ? to : from + (to - from) * (static_cast<double>(i) / static_cast<double>(count - 1)));
  } else {
    r->fail("values", "missing: values = [...] or from/to/count");
  }
  r->finish();
  return s;
}

std::vector<OutputSpec> read_outputs(TableReader& root) {
  std::vector<OutputSpec> outs;
  for (auto& r : root.tables("output")) {
    OutputSpec o;
    o.name = r.required_string("name");
    if (!is_portable_name(o.name, false))
      r.fail("name", "\"" + o.name + "\" is not a valid output name (letters, digits, _ and - only)");
    for (const auto& other : outs)
      if (other.name == o.name) r.fail("name", "duplicate output name \"" + o.name + "\"");
    o.kind = r.required_string("kind");
    // The other keys belong to the stage of this kind, which reads o.table with its own TableReader.
    outs.push_back(std::move(o));
  }
  return outs;
}

// Reads the whole scene; `with_sweep` false reads one sweep point (the [sweep] table is dropped).
SceneSpec build(std::string_view text, const std::filesystem::path& file, const std::vector<std::string>& overrides,
                bool with_sweep) {
  const std::string file_name = file.string();
  toml::table doc = parse_document(text, file_name, overrides);
  if (!with_sweep) doc.erase("sweep");

  SceneSpec spec;
  spec.file = file;
  spec.text = std::string(text);
  spec.overrides = overrides;
  spec.name = file.stem().string();
  if (spec.name.empty()) spec.name = "scene";

  TableReader root(doc, "", file_name);
  if (auto s = root.table("scene")) {
    if (auto name = s->optional_string("name")) {
      if (!is_portable_name(*name, true))
        s->fail("name", "\"" + *name + "\" is not a valid scene name (letters, digits, _, - and . only; it names "
                        "the output folder)");
      spec.name = *name;
    }
    spec.description = s->string("description", "");
    s->finish();
  }
  spec.model = read_model(root, spec.warnings);
  spec.initial = read_initial(root, spec.model.links.size());
  spec.integrator = read_integrator(root);
  spec.simulation = read_simulation(root);
  spec.poincare = read_poincare(root, spec.model);
  if (with_sweep) spec.sweep = read_sweep(root);
  spec.outputs = read_outputs(root);
  for (auto t : stage_tables) root.allow({t});
  root.finish();

  // Copies of toml nodes lose their source positions, so the output tables come from a second parse.
  if (!spec.outputs.empty()) {
    toml::table again = parse_document(text, file_name, overrides);
    auto& entries = *again.get_as<toml::array>("output");
    for (std::size_t i = 0; i < spec.outputs.size(); ++i) spec.outputs[i].table = std::move(*entries.get_as<toml::table>(i));
  }
  spec.source = std::move(doc);

  if (spec.sweep) {
    const toml::table& sweep_table = *spec.source.get_as<toml::table>("sweep");
    // The key must lead somewhere: try it once on a scratch copy, and place its error at sweep.key.
    try {
      toml::table scratch = spec.source;
      apply_override(scratch, sweep_override(*spec.sweep, 0));
    } catch (const SceneError& e) {
      const SourceLocation at = locate(sweep_table.get("key")->source(), file_name);
      throw SceneError(at.file, at.line, at.column, "sweep.key", e.message);
    }
    for (std::size_t i = 0; i < spec.sweep->values.size(); ++i) {
      try {
        sweep_point(spec, i);
      } catch (const SceneError& e) {
        const toml::node* values = sweep_table.get("values");
        const toml::node* at_node = values ? values->as_array()->get(i) : sweep_table.get("count");
        const SourceLocation at = locate(at_node->source(), file_name);
        throw SceneError(at.file, at.line, at.column, values ? "sweep.values[" + std::to_string(i) + "]" : "sweep",
                         "with " + sweep_override(*spec.sweep, i) + ": " +
                             (e.key.empty() ? e.message : e.key + ": " + e.message));
      }
    }
  }
  return spec;
}

}  // namespace

SceneSpec parse_scene(std::string_view text, const std::filesystem::path& name_for_errors,
                      const std::vector<std::string>& overrides) {
  return build(text, name_for_errors, overrides, true);
}

SceneSpec load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status))
    throw SceneError(file.string(), 0, 0, "", "cannot read the scene: no such file");
  if (std::filesystem::is_directory(status))
    throw SceneError(file.string(), 0, 0, "", "cannot read the scene: this is a directory, not a .toml file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(file.string(), 0, 0, "", std::string("cannot read the scene: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), file, overrides);
}

std::string sweep_override(const SweepSpec& sweep, std::size_t i) {
  return sweep.key + "=" + format_number(sweep.values.at(i));
}

SceneSpec sweep_point(const SceneSpec& scene, std::size_t i) {
  if (!scene.sweep) throw std::logic_error("sweep_point: the scene has no [sweep]");
  std::vector<std::string> overrides = scene.overrides;
  overrides.push_back(sweep_override(*scene.sweep, i));
  return build(scene.text, scene.file, overrides, false);
}

std::vector<std::string> state_columns(std::size_t links) {
  std::vector<std::string> out;
  for (const char* prefix : {"", "d"})
    for (std::size_t i = 1; i <= links; ++i) {
      out.push_back(std::string(prefix) + "phi" + std::to_string(i));
      out.push_back(std::string(prefix) + "theta" + std::to_string(i));
    }
  return out;
}

}  // namespace cardan
