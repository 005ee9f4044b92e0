// --set KEY=VALUE overrides: plain, wildcard, array and string literals, new keys validated like
// any other, and errors that name the override.
#include <catch2/catch.hpp>

#include <string>

#include "scene/scene.hpp"
#include "scene/toml_internal.hpp"

using cardan::SceneError;
using cardan::SceneSpec;
using Catch::Matchers::Contains;

namespace {

const std::string two_links = R"([model]
omega = 0.5
[[model.link]]
mass = 1
length = 20
inertia = [0.5, 0.5, 0.5]
stiffness = 35
[[model.link]]
mass = 1
length = 20
inertia = [0.5, 0.5, 0.5]
[initial]
phi = [0.3, 0.1]
theta = [0.2, 0.1]
[integrator]
method = "dopri5"
)";

SceneSpec with(const std::vector<std::string>& overrides) {
  return cardan::parse_scene(two_links, "scenes/two.toml", overrides);
}

// The error the overrides raise; fails the test if they are accepted.
std::string error_with(const std::vector<std::string>& overrides) {
  try {
    with(overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  FAIL("the overrides were accepted");
  return {};
}

}  // namespace

TEST_CASE("a plain override replaces one value", "[scene][set]") {
  const SceneSpec s = with({"model.link[0].stiffness=36"});
  CHECK(s.model.links[0].stiffness == 36.0);
  CHECK(s.model.links[1].stiffness == 0.0);
  CHECK(s.overrides == std::vector<std::string>{"model.link[0].stiffness=36"});
  // A new key in an existing table is fine if the reader knows it.
  CHECK(with({"model.link[1].damping=0.5"}).model.links[1].damping == 0.5);
  CHECK(with({"model.gravity = 1.5"}).model.gravity == 1.5);
}

TEST_CASE("later overrides win", "[scene][set]") {
  CHECK(with({"model.omega=1", "model.omega=2"}).model.omega == 2.0);
}

TEST_CASE("[*] sets every element of an array of tables", "[scene][set]") {
  const SceneSpec s = with({"model.link[*].stiffness=36.5"});
  CHECK(s.model.links[0].stiffness == 36.5);
  CHECK(s.model.links[1].stiffness == 36.5);
  CHECK(with({"initial.phi[*]=0.25"}).initial.phi == std::vector<double>{0.25, 0.25});
}

TEST_CASE("array, string and table literals", "[scene][set]") {
  CHECK(with({"initial.phi=[0.5, -0.5]"}).initial.phi == std::vector<double>{0.5, -0.5});
  CHECK((with({"integrator.method=\"fehlberg78\""}).integrator.method == cardan::Method::fehlberg78));
  // The shell turns --set integrator.method="rk4" into integrator.method=rk4: a bare word is a string.
  CHECK((with({"integrator.method=rk4"}).integrator.method == cardan::Method::rk4));
  CHECK(with({"model.link[1].inertia=\"cylinder\""}).model.links[1].inertia_from_cylinder);
  CHECK(with({"simulation={t_end = 5, sample_dt = 1}"}).simulation.t_end == 5.0);
}

TEST_CASE("bad paths name the override", "[scene][set]") {
  CHECK(error_with({"model.lnk[0].stiffness=1"}) ==
        "--set model.lnk[0].stiffness=1: `model.lnk` does not exist, did you mean `model.link`?");
  CHECK_THAT(error_with({"model.link[2].mass=1"}), Contains("`model.link` has 2 entries, so index 2 does not exist"));
  CHECK_THAT(error_with({"sweep.key=\"a\""}), Contains("--set sweep.key=\"a\": `sweep` does not exist"));
  CHECK_THAT(error_with({"model.omega.x=1"}), Contains("`model.omega` is a floating-point number, not a table"));
  CHECK_THAT(error_with({"model[0]=1"}), Contains("`model` is a table, not an array"));
  CHECK_THAT(error_with({"model..omega=1"}), Contains("is not a key path"));
  CHECK_THAT(error_with({"model.omega"}), Contains("expected KEY=VALUE"));
  CHECK_THAT(error_with({"model.omega="}), Contains("missing value"));
}

TEST_CASE("bad literals name the override", "[scene][set]") {
  CHECK_THAT(error_with({"initial.phi=[0.3,"}), Contains("--set initial.phi=[0.3,: `[0.3,` is not a TOML value"));
  CHECK_THAT(error_with({"model.omega=1.2.3"}), Contains("is not a TOML value"));
}

TEST_CASE("overridden values are validated and errors name the override", "[scene][set]") {
  CHECK(error_with({"model.link[0].stifness=36"}) ==
        "--set model.link[0].stifness=36: model.link[0].stifness: unknown key `stifness`, did you mean `stiffness`?");
  CHECK(error_with({"model.link[1].mass=-1"}) == "--set model.link[1].mass=-1: model.link[1].mass: must be > 0 (got -1)");
  CHECK_THAT(error_with({"initial.phi=[0.3]"}),
             Contains("--set initial.phi=[0.3]: initial.phi: has 1 entry but the model has 2 links"));
  CHECK_THAT(error_with({"integrator.method=\"dopri\""}), Contains("did you mean \"dopri5\"?"));
  CHECK_THAT(error_with({"model.link[*].mass=\"heavy\""}),
             Contains("--set model.link[*].mass=\"heavy\": model.link[0].mass: expected a number, got a string"));
}

TEST_CASE("apply_override works on any table", "[scene][set]") {
  toml::table t = toml::parse("[a]\nb = [{c = 1}, {c = 2}]\n");
  cardan::apply_override(t, "a.b[*].c=3");
  CHECK(t["a"]["b"][0]["c"].value<int>() == 3);
  CHECK(t["a"]["b"][1]["c"].value<int>() == 3);
  cardan::apply_override(t, "a.d=true");
  CHECK(t["a"]["d"].value<bool>() == true);
}
