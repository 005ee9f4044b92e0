// Scene text -> SceneSpec: the model, the initial state, the integrator, the run, the map and the
// sweep here; the camera and the outputs in read_outputs.cpp.
//
// Besides each key's own range, the loader refuses up front what could not finish: more links
// than the dynamics hold, an inertia that overflows, a chain whose mass matrix double precision
// cannot factor, more samples than memory holds, a run that needs more steps than the budget
// allows (chain_limits.hpp bounds both from the chain's numbers).
#include "scene/scene.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>

#include "io/system.hpp"
#include "scene/chain_limits.hpp"
#include "scene/readers.hpp"
#include "scene/table_reader.hpp"
#include "scene/toml_internal.hpp"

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

std::string triple(const std::array<double, 3>& v) {
  // Appended, not "(" + ...: GCC 12 warns falsely (-Wrestrict) on that chain.
  std::string s(1, '(');
  s.append(format_number(v[0])).append(", ").append(format_number(v[1])).append(", ").append(format_number(v[2]));
  return s.append(")");
}

// A warning shared by several links becomes one line naming all of them, at the first one.
struct LinkWarnings {
  struct Entry {
    std::string first_location, message;
    std::vector<std::string> keys;
  };
  std::vector<Entry> entries;
  void add(const TableReader& r, std::string_view key, const std::string& message) {
    for (Entry& e : entries)
      if (e.message == message) {
        e.keys.push_back(r.path(key));
        return;
      }
    const std::string at = r.message_at(key, "");
    entries.push_back({at.substr(0, at.find(r.path(key))), message, {r.path(key)}});
  }
  void flush(std::vector<std::string>& out) const {
    for (const Entry& e : entries) {
      std::string keys;
      for (const auto& k : e.keys) keys += (keys.empty() ? "" : ", ") + k;
      out.push_back(e.first_location + keys + ": " + e.message);
    }
  }
};

// One [[model.link]] entry.
LinkSpec read_link(TableReader& r, LinkWarnings& warnings) {
  LinkSpec l;
  l.mass = r.required_number("mass", Range::positive());
  l.length = r.required_number("length", Range::positive());
  l.com = r.number("com", l.length / 2, Range::non_negative());
  l.radius = r.number("radius", l.radius, Range::positive());
  l.stiffness = r.number("stiffness", 0.0, Range::non_negative());
  l.damping = r.number("damping", 0.0, Range::non_negative());

  l.point_mass = r.boolean("point_mass", false);
  if (l.point_mass && r.has("inertia"))
    r.fail("inertia", "point_mass = true drops the link's rotational kinetic energy: give no inertia");
  switch (l.point_mass ? ValueType::other : r.type("inertia")) {
    case ValueType::other:
      if (!l.point_mass) r.fail("inertia", "expected [I1, I2, I3] or \"cylinder\", got " + r.describe("inertia"));
      l.inertia = {0, 0, 0};
      break;
    case ValueType::none:
      r.fail("inertia", "missing: give [I1, I2, I3] (kg m^2, about the centre of mass, axis 3 along the link) "
                        "or \"cylinder\"");
    case ValueType::string:
      r.required_string("inertia", {"cylinder"});
      l.inertia_from_cylinder = true;
      l.inertia = cylinder_inertia(l.mass, l.radius, l.length);
      if (!(std::isfinite(l.inertia[0]) && std::isfinite(l.inertia[2])))
        r.fail("inertia", "\"cylinder\" of mass " + format_number(l.mass) + ", radius " + format_number(l.radius) +
                              " and length " + format_number(l.length) + " has an inertia beyond floating point " +
                              triple(l.inertia));
      break;
    case ValueType::array: {
      const auto v = *r.optional_numbers("inertia", 3, Range::non_negative());
      l.inertia = {v[0], v[1], v[2]};
      break;
    }
    default:
      r.fail("inertia", "expected [I1, I2, I3] or \"cylinder\", got " + r.describe("inertia"));
  }
  const std::string zero_inertia =
      l.point_mass ? "point_mass = true: the link has no rotational kinetic energy (the paper's simplification of "
                     "link 2); the mass matrix becomes singular where theta no longer moves the link (phi = +-90 "
                     "degrees), and a run that gets there stops"
                   : "zero inertia: a point mass; the mass matrix can become singular (at phi = +-90 degrees theta no "
                     "longer moves the link), and a run that gets there stops";

  const auto& I = l.inertia;
  static constexpr const char* names[3] = {"I1", "I2", "I3"};
  const double scale = I[0] + I[1] + I[2];
  for (int c = 0; c < 3; ++c) {
    const int a = (c + 1) % 3, b = (c + 2) % 3;
    if (I[a] + I[b] < I[c] - 1e-12 * scale) {
      warnings.add(r, "inertia",
                   triple(I) + " breaks the triangle inequality " + names[std::min(a, b)] + " + " +
                       names[std::max(a, b)] + " >= " + names[c] +
                       " of every rigid body (the paper's parameter set does; against a solid cylinder its I1 and "
                       "I3 look swapped: docs/model.md, \"The paper's parameter set\"); the run uses these numbers "
                       "as given, inertia = \"cylinder\" computes a physical one");
      break;
    }
  }
  if (I[0] == 0 && I[1] == 0 && I[2] == 0) {
    warnings.add(r, l.point_mass ? "point_mass" : "inertia", zero_inertia);
  } else if (I[0] == 0 || I[1] == 0 || I[2] == 0) {
    std::string zeros;
    for (int c = 0; c < 3; ++c)
      if (I[c] == 0) zeros += std::string(zeros.empty() ? "" : ", ") + names[c];
    warnings.add(r, "inertia", "inertia " + zeros + " is zero: the mass matrix can become singular (e.g. at phi = "
                               "+-90 degrees), and a run that gets there stops");
  }
  if (l.com > l.length)
    warnings.add(r, "com", "com (" + format_number(l.com) + ") is larger than length (" + format_number(l.length) +
                               "): the centre of mass lies beyond the next joint");
  r.finish();
  return l;
}

// Where a key was set ("scenes/x.toml:12:3", "--set model.omega=1e-9"), for messages about it.
std::string site(const TableReader& r, std::string_view key) {
  const std::string at = r.message_at(key, "");
  const std::size_t end = at.find(": " + r.path(key));
  return end == std::string::npos ? at : at.substr(0, end);
}

// Refuses a chain whose mass matrix double precision cannot factor in any configuration
// (chain_limits.hpp). The error sits at the key that differs most between the two links that
// span it, on the link where it is further from 1 (in SI units).
void check_mass_span(const ModelSpec& m, std::vector<TableReader>& links) {
  const MassSpan span = mass_span(m);
  if (!span.singular()) return;
  const auto large = static_cast<std::size_t>(span.large), small = static_cast<std::size_t>(span.small);
  const LinkSpec &a = m.links[large], &b = m.links[small];
  auto largest = [](const LinkSpec& l) { return std::max({l.inertia[0], l.inertia[1], l.inertia[2]}); };
  struct Quantity {
    const char* key;
    double large, small;
    const char* unit;
  };
  const Quantity quantities[] = {{"length", a.length, b.length, "m"},
                                 {"mass", a.mass, b.mass, "kg"},
                                 {"com", a.com, b.com, "m"},
                                 {"inertia", largest(a), largest(b), "kg m^2"},
                                 {"radius", a.radius, b.radius, "m"}};
  const Quantity* cause = nullptr;
  double worst = 0;
  for (const Quantity& q : quantities) {
    // A "cylinder" inertia follows from the mass, radius and length.
    const bool inertia = std::string_view(q.key) == "inertia";
    const bool given = (links[large].has(q.key) && !(inertia && a.inertia_from_cylinder)) ||
                       (links[small].has(q.key) && !(inertia && b.inertia_from_cylinder));
    const bool shapes = std::string_view(q.key) != "radius" || a.inertia_from_cylinder || b.inertia_from_cylinder;
    if (!given || !shapes || !(q.large > 0 && q.small > 0)) continue;
    if (const double ratio = std::log(q.large / q.small); ratio > worst) worst = ratio, cause = &q;
  }
  const std::string message =
      "link " + std::to_string(large + 1) + " turns about its joint with at least " + approx(span.low) +
      " kg m^2 in any configuration, link " + std::to_string(small + 1) + " with at most " + approx(span.high) +
      " kg m^2: beyond the 1e10 between the largest and smallest pivots of the mass matrix that double precision "
      "resolves, so every step would stop with a singular mass matrix";
  if (!cause) links[large].fail(message + ". Bring the links' sizes closer");
  const bool at_large = std::abs(std::log(cause->large)) >= std::abs(std::log(cause->small));
  links[at_large ? large : small].fail(
      cause->key, message + ". The cause: link " + std::to_string(large + 1) + "'s " + cause->key + " " +
                      approx(cause->large) + " " + cause->unit + " against link " + std::to_string(small + 1) + "'s " +
                      approx(cause->small) + " " + cause->unit + "; bring them closer");
}

// [model] and its links.
ModelSpec read_model(TableReader& root, std::vector<std::string>& warnings) {
  ModelSpec m;
  auto r = root.table("model");
  if (!r) root.fail("model", "missing [model] table with at least one [[model.link]]");
  m.kinematics = r->choice("kinematics", Kinematics::gimbal, kinematics_names);
  m.gravity = r->number("gravity", m.gravity, Range::non_negative());
  m.omega = r->number("omega", m.omega);
  m.psi0 = r->number("psi0", m.psi0);
  m.dynamics = r->choice("dynamics", m.dynamics, dynamics_names);
  auto links = r->tables("link");
  if (links.empty()) r->fail("link", "missing: at least one [[model.link]] table is required");
  if (links.size() > max_links)
    links[max_links].fail("at most " + std::to_string(max_links) + " links (" + std::to_string(2 * max_links) +
                          " degrees of freedom) are supported, this is link " + std::to_string(max_links + 1));
  LinkWarnings lw;
  for (auto& link : links) m.links.push_back(read_link(link, lw));
  lw.flush(warnings);
  check_mass_span(m, links);
  if (m.dynamics == DynamicsForm::closed_form) {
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
      r->fail(key, "has " + std::to_string(v->size()) + (v->size() == 1 ? " entry" : " entries") + " but " + per_link);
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
  s.method = r->choice("method", s.method, method_names);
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

SimulationSpec read_simulation(TableReader& root, std::size_t links, const io::MemoryBudget& budget) {
  SimulationSpec s;
  auto r = root.table("simulation");
  if (!r) return s;
  s.t_end = r->number("t_end", s.t_end, Range::positive());
  s.sample_dt = r->number("sample_dt", s.sample_dt, Range::positive());
  if (s.sample_dt > s.t_end)
    r->fail("sample_dt", "must be <= simulation.t_end (" + format_number(s.sample_dt) + " > " +
                             format_number(s.t_end) + ")");
  // The samples are kept in memory (every output of a run reads the same record).
  const double rows = std::floor(s.t_end / s.sample_dt) + 1;
  const double bytes = rows * static_cast<double>(8 * (1 + 4 * links));
  const std::string asks = "asks for " + format_number(rows) + " samples over t_end = " + format_number(s.t_end) +
                           " s (" + io::mib_text(static_cast<std::uint64_t>(std::min(bytes, 1.8e19))) + ")";
  if (rows > 1e9) r->fail("sample_dt", asks + ", more than the 1e9 a run keeps: raise sample_dt");
  if (budget.bytes > 0 && bytes > static_cast<double>(budget.bytes))
    r->fail("sample_dt", asks + ", and a run keeps its samples in memory: more than " + budget.why +
                             ". Raise sample_dt or shorten t_end");
  r->finish();
  return s;
}

std::optional<PoincareSpec> read_poincare(TableReader& root, const ModelSpec& model, const io::MemoryBudget& budget) {
  auto r = root.table("poincare");
  if (!r) return std::nullopt;
  PoincareSpec p;
  p.kind = r->choice("kind", p.kind, map_kind_names);
  p.periods = r->integer("periods", p.periods, Range::closed(1, 1e12));
  p.transient = r->integer("transient", p.transient, Range::non_negative());
  if (p.transient >= p.periods)
    r->fail("transient", "must be < poincare.periods (" + std::to_string(p.transient) + " >= " +
                             std::to_string(p.periods) + "): no points would be left");
  p.phase = r->number("phase", p.phase);
  const auto columns = state_columns(model.links.size());
  std::vector<std::string_view> names(columns.begin(), columns.end());
  p.section = r->optional_string("section", Choices(std::span<const std::string_view>(names))).value_or("");
  p.value = r->number("value", p.value);
  p.direction = r->choice("direction", p.direction, direction_names);
  if (p.kind == MapKind::section && p.section.empty())
    r->fail("section", "missing: kind = \"section\" needs the state column that crosses, e.g. \"dtheta1\"");
  if (p.kind == MapKind::strobe && (r->has("section") || r->has("value") || r->has("direction")))
    r->fail(r->has("section") ? "section" : r->has("value") ? "value" : "direction",
            "is a key of kind = \"section\" maps; this map is kind = \"strobe\"");
  if (model.omega == 0)
    r->fail("a Poincare map needs a driven model: its period is T = 2 pi / |model.omega|, and model.omega is 0");
  // More points than memory holds would stop the run half-way (std::bad_alloc). A strobe map's
  // run keeps the state of every period (the transient too), then the map's rows.
  const double width = static_cast<double>(4 * model.links.size());
  const double kept = static_cast<double>(p.periods - p.transient);
  const double bytes = 8 * (kept * (2 + width) + (p.kind == MapKind::strobe ? static_cast<double>(p.periods) * width : 0));
  if (budget.bytes > 0 && bytes > static_cast<double>(budget.bytes))
    r->fail("periods", "keeps " + std::to_string(p.periods - p.transient) + " points (" +
                           io::mib_text(static_cast<std::uint64_t>(std::min(bytes, 1.8e19))) +
                           " with the run's states) in memory, more than " + budget.why + ": ask for fewer periods");
  r->finish();
  return p;
}

// [sweep]: the key and its values (each value is checked by reading the scene with it, below).
std::optional<SweepSpec> read_sweep(TableReader& root) {
  auto r = root.table("sweep");
  if (!r) return std::nullopt;
  SweepSpec s;
  s.key = r->required_string("key");
  s.values = read_values(*r);
  r->finish();
  return s;
}

// [scan]: two axes, each a key and its values, and the indicator over their plane.
std::optional<ScanSpec> read_scan(TableReader& root, const ModelSpec& model) {
  auto r = root.table("scan");
  if (!r) return std::nullopt;
  ScanSpec s;
  s.indicator = r->choice("indicator", s.indicator, indicator_names);
  s.periods = r->integer("periods", s.periods, Range::closed(1, 1e9));
  s.transient = r->integer("transient", s.transient, Range::non_negative());
  if (s.transient >= s.periods)
    r->fail("transient", "must be < scan.periods (" + std::to_string(s.transient) + " >= " + std::to_string(s.periods) + ")");
  if (auto t = r->optional_number("threshold", Range::positive())) s.threshold = *t;
  for (const char* name : {"x", "y"}) {
    auto a = r->table(name);
    if (!a) r->fail(name, std::string("missing: the ") + name + " axis, e.g. " + name +
                              " = {key = \"model.link[*].stiffness\", from = 33, to = 37.5, count = 64}");
    ScanAxis& axis = std::string(name) == "x" ? s.x : s.y;
    axis.key = a->required_string("key");
    axis.values = read_values(*a);
    a->finish();
  }
  if (s.cells() > 100'000'000) r->fail("scan: more than 1e8 cells");
  if (model.omega == 0) r->fail("a scan counts drive periods, and model.omega is 0");
  r->finish();
  return s;
}

// Refuses a run of `seconds` that stops at `stops` times and needs more steps than
// integrator.max_steps allows (chain_limits.hpp); `what` is what lasts that long, `shorter`
// what would make it shorter, `fewer_stops` what would make it stop less often.
void check_step_budget(const TableReader& r, std::string_view key, const SceneSpec& s, const IntegratorSpec& integrator,
                       double seconds, double stops, const std::string& what, const std::string& shorter,
                       const std::string& fewer_stops = "") {
  const StepBound b = minimum_steps(s.model, s.initial, integrator, seconds, stops);
  if (b.steps > static_cast<double>(s.integrator.max_steps))
    r.fail(key, what + " lasts " + approx(seconds) + " s: at least " + approx(b.steps) + " steps (" + b.why +
                    "), more than integrator.max_steps = " + std::to_string(s.integrator.max_steps) +
                    ". Raise integrator.max_steps, or " + (b.by_stops && !fewer_stops.empty() ? fewer_stops : shorter));
}

// The map's run: periods drive periods, at poincare.periods, or at model.omega when a single
// period is already beyond the budget. Both keys are named.
void check_map_budget(TableReader& root, const SceneSpec& s) {
  const PoincareSpec& p = *s.poincare;
  TableReader map = *root.table("poincare"), model = *root.table("model");
  IntegratorSpec integrator = s.integrator;
  // Sections are located on dopri5's dense output, whatever "auto" would take.
  if (p.kind == MapKind::section && integrator.method == Method::automatic) integrator.method = Method::dopri5;
  const double T = drive_period(s.model.omega);
  const double periods = static_cast<double>(p.periods), stops = p.kind == MapKind::strobe ? periods : 0;
  const bool one_is_too_long = minimum_steps(s.model, s.initial, integrator, T, 0).steps > static_cast<double>(s.integrator.max_steps);
  const std::string periods_text = "poincare.periods = " + std::to_string(p.periods);
  const std::string omega_text = "model.omega = " + format_number(s.model.omega) + " rad/s";
  if (one_is_too_long)
    check_step_budget(model, "omega", s, integrator, T, 0,
                      "one drive period 2 pi / |model.omega| of the map's " + std::to_string(p.periods) + " (" +
                          periods_text + ", at " + site(map, "periods") + ")",
                      "drive faster (a larger |model.omega|)");
  check_step_budget(map, "periods", s, integrator, periods * T, stops,
                    "the map of " + std::to_string(p.periods) + " drive periods of 2 pi / |model.omega| = " + approx(T) +
                        " s (" + omega_text + ", at " + site(model, "omega") + ")",
                    "ask for fewer poincare.periods or drive faster (a larger |model.omega|)",
                    "ask for fewer poincare.periods");
}

// Reads the whole scene from its document (after overrides) against the memory budget; build()
// checks the sweep values.
SceneSpec read_document(const toml::table& doc, const std::filesystem::path& file,
                        const std::vector<std::string>& overrides, const io::MemoryBudget& budget) {
  const std::string file_name = file.string();
  SceneSpec spec;
  spec.file = file;
  spec.overrides = overrides;
  spec.name = file.stem().string();
  if (spec.name.empty()) spec.name = "scene";

  TableReader root(&doc, "", file_name);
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
  spec.simulation = read_simulation(root, spec.model.links.size(), budget);
  if (auto r = root.table("simulation")) {
    const SimulationSpec& sim = spec.simulation;
    check_step_budget(*r, "t_end", spec, spec.integrator, sim.t_end, std::floor(sim.t_end / sim.sample_dt) + 1,
                      "the run", "shorten simulation.t_end", "shorten simulation.t_end or raise simulation.sample_dt");
  }
  spec.poincare = read_poincare(root, spec.model, budget);
  if (spec.poincare) check_map_budget(root, spec);
  spec.sweep = read_sweep(root);
  spec.scan = read_scan(root, spec.model);
  if (auto c = root.table("camera")) spec.camera = read_camera(*c);
  spec.outputs = read_outputs(root, spec);
  root.allow({"figure"});  // read by read_outputs as the figures' defaults
  root.finish();
  return spec;
}

// Reads the scene and checks each sweep value by reading the scene with it.
SceneSpec build(std::string_view text, const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const std::string file_name = file.string();
  const toml::table doc = parse_document(text, file_name, overrides);
  // Read once: the sweep's values are checked against the same figures.
  const io::MemoryBudget budget = io::memory_budget();
  SceneSpec spec = read_document(doc, file, overrides, budget);
  // Each value of a sweep or scan axis is checked by reading the scene with it, so its errors
  // name the value's position.
  auto check_values = [&](const toml::table& table, const std::string& prefix, const std::string& key,
                          const std::vector<double>& values) {
    const toml::node* key_node = table.get("key");
    try {
      check_parameter_key(spec, key);
    } catch (const std::invalid_argument& e) {
      const SourceLocation at = locate(key_node->source(), file_name);
      throw SceneError(at.file, at.line, at.column, prefix + ".key", e.what());
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      try {
        toml::table point = doc;
        apply_override(point, override_text(key, values[i]));
        read_document(point, file, overrides, budget);
      } catch (const SceneError& e) {
        const toml::node* list = table.get("values");
        const toml::node* at_node = list ? list->as_array()->get(i) : table.get("count");
        const SourceLocation at = locate(at_node->source(), file_name);
        throw SceneError(at.file, at.line, at.column, list ? prefix + ".values[" + std::to_string(i) + "]" : prefix,
                         "with " + override_text(key, values[i]) + ": " + (e.key.empty() ? e.message : e.key + ": " + e.message));
      }
    }
  };
  if (spec.sweep) check_values(*doc.get_as<toml::table>("sweep"), "sweep", spec.sweep->key, spec.sweep->values);
  if (spec.scan) {
    const toml::table& scan = *doc.get_as<toml::table>("scan");
    check_values(*scan.get_as<toml::table>("x"), "scan.x", spec.scan->x.key, spec.scan->x.values);
    check_values(*scan.get_as<toml::table>("y"), "scan.y", spec.scan->y.key, spec.scan->y.values);
  }
  return spec;
}

}  // namespace

std::vector<double> read_values(TableReader& r) {
  const bool has_list = r.has("values");
  const bool has_range = r.has("from") || r.has("to") || r.has("count");
  if (has_list && has_range) r.fail("values", "give either values = [...] or from/to/count, not both");
  if (has_list) {
    auto v = *r.optional_numbers("values");
    if (v.empty()) r.fail("values", "must not be empty");
    return v;
  }
  if (!has_range) r.fail("values", "missing: values = [...] or from/to/count");
  const double from = r.required_number("from");
  const double to = r.required_number("to");
  const auto count_value = r.optional_integer("count", Range::closed(2, 1e7));
  if (!count_value) r.fail("count", "missing: the number of values, >= 2 (from and to are both included)");
  return linear_values(from, to, static_cast<std::size_t>(*count_value));
}

bool is_portable_name(std::string_view s, bool allow_dot) {
  if (s.empty() || s.front() == '.') return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || (allow_dot && c == '.');
    if (!ok) return false;
  }
  return true;
}

std::vector<double> linear_values(double from, double to, std::size_t count) {
  std::vector<double> v;
  for (std::size_t i = 0; i < count; ++i)
    v.push_back(i + 1 == count ? to : from + (to - from) * (static_cast<double>(i) / static_cast<double>(count - 1)));
  return v;
}

SceneSpec parse_scene(std::string_view text, const std::filesystem::path& name_for_errors,
                      const std::vector<std::string>& overrides) {
  return build(text, name_for_errors, overrides);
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

std::string override_text(const std::string& key, double value) { return key + "=" + format_number(value); }

std::array<double, 3> cylinder_inertia(double mass, double radius, double length) {
  const double transverse = mass * (3 * radius * radius + length * length) / 12;
  return {transverse, transverse, mass * radius * radius / 2};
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

int state_column_index(std::string_view name, std::size_t links) {
  const auto cols = state_columns(links);
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return static_cast<int>(i);
  return -1;
}

bool is_angle_column(std::string_view name) { return name.starts_with("phi") || name.starts_with("theta"); }

double drive_period(double omega) {
  if (omega == 0.0) throw std::invalid_argument("the drive period 2 pi / |omega| needs model.omega != 0");
  return 2 * std::numbers::pi / std::abs(omega);
}

std::int64_t AnimationSpec::frames() const {
  return static_cast<std::int64_t>(std::floor((t_end - t_start) * fps + 1e-9)) + 1;
}

const OutputSpec* SceneSpec::output(std::string_view wanted) const {
  for (const OutputSpec& o : outputs)
    if (o.name == wanted) return &o;
  return nullptr;
}

}  // namespace cardan
