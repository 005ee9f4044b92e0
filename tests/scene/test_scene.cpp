// The scene loader through the real parser: a full scene into the spec, defaults, every kind of
// error with its line, column and key, warnings, cylinder inertia, sweeps and load_scene.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/parameters.hpp"
#include "scene/scene.hpp"
#include "scene/table_reader.hpp"

using cardan::SceneError;
using cardan::SceneSpec;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

SceneSpec parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return cardan::parse_scene(text, "scenes/test.toml", overrides);
}

// The error a scene raises; fails the test if it is accepted.
SceneError scene_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse(text, overrides);
  } catch (const SceneError& e) {
    return e;
  }
  FAIL("the scene was accepted");
  throw std::logic_error("unreachable");
}

// One link; line numbers below refer to this text.
const std::string one_link = R"([model]
omega = 0.5
[[model.link]]
mass = 1
length = 20
inertia = [0.5, 0.5, 0.5]
[initial]
phi = [0.3]
theta = [0.2]
)";

// `one_link` with line `line` (1-based) replaced.
std::string with_line(int line, const std::string& replacement) {
  std::string out, row;
  std::istringstream in(one_link);
  for (int i = 1; std::getline(in, row); ++i) out += (i == line ? replacement : row) + "\n";
  return out;
}

const std::string two_links = R"(
[scene]
name = "double"
description = "two links"

[model]
kinematics = "hooke"
gravity = 9.5
omega = 0.5
psi0 = 0.25
dynamics = "general"

[[model.link]]
mass = 1.5
length = 20
com = 10.0
inertia = [0.5, 0.6, 0.7]
stiffness = 35.005
damping = 0.1
radius = 0.1

[[model.link]]
mass = 1
length = 20
inertia = "cylinder"
radius = 0.1

[initial]
phi = [0.3, -0.1]
theta = [0.2, 0.4]
dtheta = [0.0, 1]

[integrator]
method = "fehlberg78"
rtol = 1e-9
atol = 1e-8
dt = 0.01
dt_min = 1e-10
max_steps = 1e6

[simulation]
t_end = 60
sample_dt = 0.5

[poincare]
kind = "section"
periods = 100
transient = 10
phase = 0.25
section = "dtheta2"
value = 0.1
direction = "both"

[[output]]
name = "anim"
kind = "animation"
fps = 30

[camera]
fov_deg = 40
)";

}  // namespace

TEST_CASE("a full scene fills every field of the spec", "[scene]") {
  const SceneSpec s = parse(two_links);
  CHECK(s.name == "double");
  CHECK(s.description == "two links");
  CHECK(s.file == "scenes/test.toml");
  CHECK(s.model.kinematics == cardan::Kinematics::hooke);
  CHECK(s.model.gravity == 9.5);
  CHECK(s.model.omega == 0.5);
  CHECK(s.model.psi0 == 0.25);
  CHECK((s.model.dynamics == cardan::DynamicsForm::general));
  REQUIRE(s.model.links.size() == 2);
  const auto& a = s.model.links[0];
  CHECK(a.mass == 1.5);
  CHECK(a.length == 20.0);
  CHECK(a.com == 10.0);
  CHECK(a.inertia == std::array<double, 3>{0.5, 0.6, 0.7});
  CHECK_FALSE(a.inertia_from_cylinder);
  CHECK(a.stiffness == 35.005);
  CHECK(a.damping == 0.1);
  CHECK(a.radius == 0.1);
  const auto& b = s.model.links[1];
  CHECK(b.com == 10.0);  // length / 2 when not given
  CHECK(b.stiffness == 0.0);
  CHECK(b.inertia_from_cylinder);
  CHECK(s.initial.phi == std::vector<double>{0.3, -0.1});
  CHECK(s.initial.theta == std::vector<double>{0.2, 0.4});
  CHECK(s.initial.dphi == std::vector<double>{0.0, 0.0});
  CHECK(s.initial.dtheta == std::vector<double>{0.0, 1.0});
  CHECK((s.integrator.method == cardan::Method::fehlberg78));
  CHECK(s.integrator.rtol == 1e-9);
  CHECK(s.integrator.atol == 1e-8);
  CHECK(s.integrator.dt == 0.01);
  CHECK(s.integrator.dt_min == 1e-10);
  CHECK(s.integrator.max_steps == 1'000'000);
  CHECK(s.simulation.t_end == 60.0);
  CHECK(s.simulation.sample_dt == 0.5);
  REQUIRE(s.poincare);
  CHECK((s.poincare->kind == cardan::MapKind::section));
  CHECK(s.poincare->periods == 100);
  CHECK(s.poincare->transient == 10);
  CHECK(s.poincare->phase == 0.25);
  CHECK(s.poincare->section == "dtheta2");
  CHECK(s.poincare->value == 0.1);
  CHECK((s.poincare->direction == cardan::Direction::both));
  CHECK_FALSE(s.sweep);
  REQUIRE(s.outputs.size() == 1);
  CHECK(s.outputs[0].name == "anim");
  CHECK((s.outputs[0].kind == cardan::OutputKind::animation));
  CHECK(s.outputs[0].animation.fps == 30);
  CHECK(s.camera.fov_deg == 40);
  CHECK(s.outputs[0].animation.camera.fov_deg == 40);  // the scene's camera, as the output has none
  CHECK(s.warnings.empty());
}

TEST_CASE("output keys are read with the scene, with their positions", "[scene]") {
  std::string t = two_links;
  t.replace(t.find("fps = 30"), 8, "fps = 0");
  CHECK_THAT(scene_error(t).what(), StartsWith("scenes/test.toml:57:7: output[0].fps: must be >= 0.001 and <= 10000 (got 0)"));
  t = two_links;
  t.replace(t.find("fps = 30"), 8, "fsp = 30");
  CHECK_THAT(scene_error(t).what(), Contains("output[0].fsp: unknown key `fsp`, did you mean `fps`?"));
  t = two_links;
  t.replace(t.find("kind = \"animation\""), 18, "kind = \"animaton\"");
  CHECK_THAT(scene_error(t).what(), Contains("output[0].kind: unknown value \"animaton\", did you mean \"animation\"?"));
}

TEST_CASE("missing tables take defaults and the name is the file stem", "[scene]") {
  const SceneSpec s = parse(one_link);
  CHECK(s.name == "test");
  CHECK(s.model.kinematics == cardan::Kinematics::gimbal);
  CHECK(s.model.gravity == 9.81);
  CHECK(s.model.links[0].com == 10.0);
  CHECK((s.integrator.method == cardan::Method::automatic));
  CHECK(s.simulation.t_end == 10.0);
  CHECK_FALSE(s.poincare);
  CHECK(s.outputs.empty());
}

TEST_CASE("a value out of range names its line, column and key", "[scene][errors]") {
  const auto e = scene_error(with_line(4, "mass = -1"));
  CHECK(std::string(e.what()) == "scenes/test.toml:4:8: model.link[0].mass: must be > 0 (got -1)");
  CHECK(e.line == 4);
  CHECK(e.column == 8);
  CHECK(e.key == "model.link[0].mass");

  CHECK_THAT(scene_error(with_line(5, "length = 0")).what(), Contains(":5:") && Contains("model.link[0].length: must be > 0"));
  CHECK_THAT(scene_error(with_line(6, "inertia = [0.5, 0.5, -0.5]")).what(),
             Contains(":6:") && Contains("model.link[0].inertia[2]: must be >= 0 (got -0.5)"));
  CHECK_THAT(scene_error(with_line(6, "com = -1\ninertia = [1, 1, 1]")).what(), Contains("model.link[0].com: must be >= 0"));
  CHECK_THAT(scene_error(with_line(6, "radius = 0\ninertia = [1, 1, 1]")).what(), Contains("model.link[0].radius: must be > 0"));
  CHECK_THAT(scene_error(with_line(6, "stiffness = -1\ninertia = [1, 1, 1]")).what(), Contains("model.link[0].stiffness"));
  CHECK_THAT(scene_error(with_line(6, "damping = -1\ninertia = [1, 1, 1]")).what(), Contains("model.link[0].damping"));
  CHECK_THAT(scene_error(with_line(2, "gravity = -9.81")).what(), Contains(":2:") && Contains("model.gravity: must be >= 0"));
  CHECK_THAT(scene_error(one_link + "[integrator]\nrtol = 0\n").what(), Contains(":11:") && Contains("integrator.rtol: must be > 0 (got 0)"));
  CHECK_THAT(scene_error(one_link + "[integrator]\natol = -1e-9\n").what(), Contains("integrator.atol"));
  CHECK_THAT(scene_error(one_link + "[simulation]\nt_end = 0\n").what(), Contains("simulation.t_end: must be > 0"));
  CHECK_THAT(scene_error(one_link + "[simulation]\nsample_dt = -1\n").what(), Contains("simulation.sample_dt"));
  CHECK_THAT(scene_error(one_link + "[simulation]\nt_end = 1\nsample_dt = 2\n").what(), Contains("must be <= simulation.t_end"));
  CHECK_THAT(scene_error(one_link + "[model.link.x]\n").what(), Contains("model.link"));
  CHECK_THAT(scene_error(with_line(4, "mass = nan")).what(), Contains("must be finite (got nan)"));
}

TEST_CASE("a wrong type names what was expected and what came", "[scene][errors]") {
  CHECK(std::string(scene_error(with_line(5, "length = \"20\"")).what()) ==
        "scenes/test.toml:5:10: model.link[0].length: expected a number, got a string");
  CHECK_THAT(scene_error(with_line(8, "phi = 0.3")).what(), Contains("initial.phi: expected an array of numbers, got a floating-point number"));
  CHECK_THAT(scene_error(with_line(6, "inertia = 3")).what(), Contains("expected [I1, I2, I3] or \"cylinder\", got an integer"));
  CHECK_THAT(scene_error(with_line(6, "inertia = \"cylindre\"")).what(), Contains(":6:") && Contains("did you mean \"cylinder\"?"));
  CHECK_THAT(scene_error(one_link + "[integrator]\nmax_steps = 1.5\n").what(), Contains("integrator.max_steps: expected an integer"));
  CHECK_THAT(scene_error("model = 3\n").what(), Contains("scenes/test.toml:1:9: model: expected a table, got an integer"));
}

TEST_CASE("missing required values", "[scene][errors]") {
  const auto mass = scene_error(with_line(4, ""));
  CHECK_THAT(mass.what(), StartsWith("scenes/test.toml:3:") && Contains("model.link[0].mass: missing"));
  CHECK_THAT(scene_error(with_line(6, "")).what(), Contains("model.link[0].inertia: missing: give [I1, I2, I3]"));
  CHECK_THAT(scene_error(with_line(9, "")).what(), Contains("initial.theta: missing"));
  CHECK_THAT(scene_error("[model]\n").what(), Contains("model.link: missing: at least one [[model.link]]"));
  CHECK_THAT(scene_error(one_link.substr(0, one_link.find("[initial]"))).what(), Contains("initial: missing [initial] table"));
}

TEST_CASE("unknown keys suggest the nearest valid one", "[scene][errors]") {
  CHECK(std::string(scene_error(with_line(6, "stifness = 3\ninertia = [1, 1, 1]")).what()) ==
        "scenes/test.toml:6:1: model.link[0].stifness: unknown key `stifness`, did you mean `stiffness`?");
  CHECK_THAT(scene_error(one_link + "[integrater]\nmethod = \"rk4\"\n").what(),
             Contains(":10:") && Contains("integrater: unknown key `integrater`, did you mean `integrator`?"));
  CHECK_THAT(scene_error(with_line(2, "omgea = 0.5")).what(), Contains("model.omgea") && Contains("did you mean `omega`?"));
  CHECK_THAT(scene_error(one_link + "[integrator]\nmethod = \"dopri\"\n").what(),
             Contains("integrator.method: unknown value \"dopri\", did you mean \"dopri5\"?"));
  // Every table is read: one no stage knows is an error, not passed over.
  CHECK_NOTHROW(parse(one_link + "[figure]\n[camera]\n"));
  CHECK_THAT(scene_error(one_link + "[render]\nwidth = 640\n").what(), Contains("unknown key `render`"));
}

TEST_CASE("every integrator method of the list is accepted", "[scene]") {
  for (std::size_t m = 0; m < cardan::method_names.size(); ++m)
    CHECK((parse(one_link + "[integrator]\nmethod = \"" + std::string(cardan::method_names[m]) + "\"\n").integrator.method ==
          static_cast<cardan::Method>(m)));
}

TEST_CASE("a list whose length is not the number of links", "[scene][errors]") {
  CHECK(std::string(scene_error(with_line(8, "phi = [0.3, 0.1]")).what()) ==
        "scenes/test.toml:8:7: initial.phi: has 2 entries but the model has 1 link");
  std::string two = two_links;
  two.replace(two.find("theta = [0.2, 0.4]"), 18, "theta = [0.2]");
  CHECK_THAT(scene_error(two).what(), Contains("initial.theta: has 1 entry but the model has 2 links"));
  CHECK_THAT(scene_error(with_line(6, "inertia = [1, 1]")).what(), Contains("model.link[0].inertia: expected 3 numbers, got 2"));
}

TEST_CASE("TOML syntax errors keep toml++'s position", "[scene][errors]") {
  const auto e = scene_error(with_line(5, "length = = 3"));
  CHECK(e.file == "scenes/test.toml");
  CHECK(e.line == 5);
  CHECK(e.column > 0);
}

TEST_CASE("poincare and outputs are validated", "[scene][errors]") {
  CHECK_THAT(scene_error(one_link + "[poincare]\nperiods = 10\ntransient = 10\n").what(),
             Contains(":12:") && Contains("poincare.transient: must be < poincare.periods"));
  CHECK_THAT(scene_error(one_link + "[poincare]\nkind = \"section\"\n").what(), Contains("poincare.section: missing"));
  CHECK_THAT(scene_error(one_link + "[poincare]\nkind = \"section\"\nsection = \"dtheta2\"\n").what(),
             Contains("poincare.section: unknown value \"dtheta2\", did you mean \"dtheta1\"?"));
  CHECK_THAT(scene_error(with_line(2, "omega = 0") + "[poincare]\n").what(), Contains("poincare: a Poincare map needs a driven model"));
  CHECK_THAT(scene_error(one_link + "[[output]]\nname = \"a\"\nkind = \"animation\"\n[[output]]\nname = \"a\"\nkind = \"phase\"\n").what(),
             Contains(":14:") && Contains("output[1].name: duplicate output name \"a\""));
  CHECK_THAT(scene_error(one_link + "[[output]]\nname = \"a b\"\nkind = \"x\"\n").what(), Contains("not a valid output name"));
  CHECK_THAT(scene_error(one_link + "[[output]]\nname = \"a\"\n").what(), Contains("output[0].kind: missing"));
  std::string two = two_links;
  two.replace(two.find("dynamics = \"general\""), 20, "dynamics = \"closed_form\"");
  CHECK_THAT(scene_error(two).what(), Contains("model.dynamics: \"closed_form\" (the corrected Eq. 5) needs one gimbal link"));
}

TEST_CASE("inertia = \"cylinder\" is the solid cylinder about its centre", "[scene]") {
  // docs/model.md: m = 1, r = 0.1, L = 20 gives I3 = m r^2 / 2 = 0.005 and I1 = I2 = m (3 r^2 + L^2) / 12 = 33.34.
  const SceneSpec s = parse(with_line(6, "inertia = \"cylinder\"\nradius = 0.1"));
  const auto& I = s.model.links[0].inertia;
  CHECK(I[0] == Approx((3 * 0.01 + 400) / 12).epsilon(1e-14));
  CHECK(std::round(I[0] * 100) / 100 == 33.34);
  CHECK(I[1] == I[0]);
  CHECK(I[2] == Approx(0.005).epsilon(1e-14));
  CHECK(s.model.links[0].inertia_from_cylinder);
  CHECK(s.warnings.empty());  // a real body obeys the triangle inequality
}

TEST_CASE("the paper's inertia is a warning, not an error", "[scene][warnings]") {
  const SceneSpec s = parse(with_line(6, "inertia = [0.005, 0.005, 33]"));
  REQUIRE(s.warnings.size() == 1);
  CHECK_THAT(s.warnings[0], StartsWith("scenes/test.toml:6:11: model.link[0].inertia: (0.005, 0.005, 33) breaks the "
                                       "triangle inequality I1 + I2 >= I3"));
  CHECK_THAT(s.warnings[0], Contains("look swapped") && Contains("docs/model.md"));
  CHECK(s.model.links[0].inertia == std::array<double, 3>{0.005, 0.005, 33});
}

TEST_CASE("zero inertia and com beyond the link warn", "[scene][warnings]") {
  const SceneSpec point = parse(with_line(6, "inertia = [0, 0, 0]"));
  REQUIRE(point.warnings.size() == 1);
  CHECK_THAT(point.warnings[0], Contains("model.link[0].inertia: zero inertia: a point mass") && Contains("singular"));
  const SceneSpec rod = parse(with_line(6, "inertia = [1, 1, 0]"));
  REQUIRE(rod.warnings.size() == 1);
  CHECK_THAT(rod.warnings[0], Contains("inertia I3 is zero"));
  const SceneSpec far = parse(with_line(6, "inertia = [1, 1, 1]\ncom = 25"));
  REQUIRE(far.warnings.size() == 1);
  CHECK_THAT(far.warnings[0], Contains(":7:") && Contains("model.link[0].com: com (25) is larger than length (20)"));
}

TEST_CASE("sweep from/to/count includes both ends", "[scene][sweep]") {
  const SceneSpec s = parse(two_links + "[sweep]\nkey = \"model.link[*].stiffness\"\nfrom = 33\nto = 37.5\ncount = 10\n");
  REQUIRE(s.sweep);
  CHECK(s.sweep->key == "model.link[*].stiffness");
  REQUIRE(s.sweep->values.size() == 10);
  for (std::size_t i = 0; i < 10; ++i) CHECK(s.sweep->values[i] == 33.0 + 0.5 * static_cast<double>(i));
  CHECK(cardan::override_text(s.sweep->key, s.sweep->values[3]) == "model.link[*].stiffness=34.5");

  const auto param = cardan::Parameter::resolve(s, s.sweep->key);
  const SceneSpec p = cardan::with_parameters(s, {param}, {s.sweep->values[3]});
  CHECK(p.model.links[0].stiffness == 34.5);
  CHECK(p.model.links[1].stiffness == 34.5);
  CHECK(p.model.links[0].mass == 1.5);
}

TEST_CASE("sweep lists and sweep errors", "[scene][sweep]") {
  const SceneSpec s = parse(one_link + "[sweep]\nkey = \"model.link[0].stiffness\"\nvalues = [33, 35.005, 37.5]\n");
  CHECK(s.sweep->values == std::vector<double>{33, 35.005, 37.5});
  CHECK(cardan::with_parameters(s, {cardan::Parameter::resolve(s, s.sweep->key)}, {s.sweep->values[1]}).model.links[0].stiffness ==
        35.005);

  const std::string head = one_link + "[sweep]\n";
  CHECK_THAT(scene_error(head + "key = \"model.link[0].mass\"\nfrom = 1\nto = 2\ncount = 1\n").what(),
             Contains("sweep.count: must be >= 2 and <= 1e+07 (got 1)"));
  CHECK_THAT(scene_error(head + "key = \"model.link[0].mass\"\nvalues = [1]\nfrom = 1\n").what(), Contains("not both"));
  CHECK_THAT(scene_error(head + "key = \"model.link[0].mass\"\nvalues = []\n").what(), Contains("sweep.values: must not be empty"));
  CHECK_THAT(scene_error(head + "key = \"model.link[0].mass\"\n").what(), Contains("sweep.values: missing"));
  CHECK_THAT(scene_error(head + "key = \"model.lnk[*].mass\"\nvalues = [1]\n").what(),
             Contains(":11:7: sweep.key: `model.lnk[*].mass` is not a key a sweep or scan can set, did you mean `model.link[*].mass`?"));
  // Each value is checked against the scene, at its place in the list.
  CHECK_THAT(scene_error(head + "key = \"model.link[*].mass\"\nvalues = [1, -1]\n").what(),
             Contains(":12:14: sweep.values[1]: with model.link[*].mass=-1: model.link[0].mass: must be > 0 (got -1)"));
}

TEST_CASE("load_scene reads a file and names a missing one", "[scene]") {
  const auto dir = std::filesystem::temp_directory_path() / "cardan_tests_scene";
  std::filesystem::create_directories(dir);
  const auto file = dir / "pendulum.toml";
  std::ofstream(file) << one_link;
  const SceneSpec s = cardan::load_scene(file, {"model.link[0].mass=2"});
  CHECK(s.name == "pendulum");
  CHECK(s.file == file);
  CHECK(s.model.links[0].mass == 2.0);

  const auto missing = dir / "nope.toml";
  try {
    cardan::load_scene(missing);
    FAIL("a missing file was accepted");
  } catch (const SceneError& e) {
    CHECK(std::string(e.what()) == missing.string() + ": cannot read the scene: no such file");
  }
  CHECK_THROWS_WITH(cardan::load_scene(dir), Contains("is a directory"));
  std::filesystem::remove_all(dir);
}
