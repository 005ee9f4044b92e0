// TableReader: typed getters, bounds, choices, nested tables and unknown-key suggestions, each
// error naming its line, column and full key path.
#include <catch2/catch.hpp>

#include <array>
#include <functional>
#include <string>

#include "scene/table_reader.hpp"
#include "scene/toml_internal.hpp"

using cardan::Range;
using cardan::SceneError;
using cardan::TableReader;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// The error `f` throws; fails the test if it throws none.
SceneError error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const SceneError& e) {
    return e;
  }
  FAIL("no SceneError was thrown");
  throw std::logic_error("unreachable");
}

// A camera-like [[output]] entry, as another stage would read it.
constexpr const char* output_text = R"([[output]]
name = "a"
[[output]]
name = "b"
[[output]]
name = "anim"
kind = "animation"
fov = 180
fps = 30
frames = 2.5
count = 1e3
loop = "yes"
projection = "ortho"
size = [640, 480]
background = [0, 0.5]
layers = ["links", "trail"]
[output.light]
color = [1, 1, "white"]
)";

struct Fixture {
  toml::table doc = toml::parse(std::string_view(output_text), std::string_view("scenes/cam.toml"));
  const toml::table& entry = *doc["output"][2].as_table();
  TableReader r{&entry, "output[2]", "scenes/cam.toml"};
};

}  // namespace

TEST_CASE("numbers accept integers and check bounds with the full path", "[scene][reader]") {
  Fixture f;
  CHECK(f.r.number("fps", 24.0, Range::positive()) == 30.0);
  CHECK(f.r.number("missing", 24.0) == 24.0);
  const auto e = error_of([&] { f.r.number("fov", 45.0, Range::open(0, 180)); });
  CHECK(e.file == "scenes/cam.toml");
  CHECK(e.line == 8);
  CHECK(e.column == 7);
  CHECK(e.key == "output[2].fov");
  CHECK(std::string(e.what()) == "scenes/cam.toml:8:7: output[2].fov: must be > 0 and < 180 (got 180)");
}

TEST_CASE("integers accept integral floats only", "[scene][reader]") {
  Fixture f;
  CHECK(f.r.integer("count", 0) == 1000);
  CHECK_THAT(error_of([&] { f.r.integer("frames", 0); }).what(),
             Contains(":10:") && Contains("output[2].frames: expected an integer, got 2.5"));
  CHECK_THAT(error_of([&] { f.r.integer("fps", 0, Range::at_least(60)); }).what(), Contains("must be >= 60 (got 30)"));
}

TEST_CASE("wrong types are named", "[scene][reader]") {
  Fixture f;
  CHECK_THAT(error_of([&] { f.r.boolean("loop", false); }).what(),
             Contains(":12:") && Contains("output[2].loop: expected true or false, got a string"));
  CHECK_THAT(error_of([&] { f.r.number("name", 0); }).what(), Contains("expected a number, got a string"));
  CHECK_THAT(error_of([&] { f.r.string("fps", ""); }).what(), Contains("expected a string, got an integer"));
  CHECK_THAT(error_of([&] { f.r.table("fps"); }).what(), Contains("expected a table, got an integer"));
}

TEST_CASE("string choices suggest the nearest", "[scene][reader]") {
  Fixture f;
  CHECK(f.r.string("kind", "", {"animation", "timeseries"}) == "animation");
  const auto e = error_of([&] { f.r.string("projection", "perspective", {"perspective", "orthographic"}); });
  CHECK(e.line == 13);
  CHECK_THAT(e.what(), Contains("did you mean \"orthographic\"?") && Contains("`perspective`, `orthographic`"));
  constexpr std::array<std::string_view, 2> kinds{"animation", "phase"};
  CHECK(f.r.required_string("kind", kinds) == "animation");
  CHECK_THAT(error_of([&] { f.r.required_string("title"); }).what(),
             Contains("output[2].title: missing") && StartsWith("scenes/cam.toml:5:"));
}

TEST_CASE("number and string arrays", "[scene][reader]") {
  Fixture f;
  CHECK(f.r.numbers("size", {}, 2, Range::positive()) == std::vector<double>{640, 480});
  CHECK(f.r.numbers("absent", {1, 2}) == std::vector<double>{1, 2});
  CHECK_THAT(error_of([&] { f.r.numbers("size", {}, 3); }).what(), Contains("output[2].size: expected 3 numbers, got 2"));
  CHECK_THAT(error_of([&] { f.r.numbers("background", {}, 2, Range::positive()); }).what(),
             Contains(":15:") && Contains("output[2].background[0]: must be > 0 (got 0)"));
  CHECK(*f.r.optional_strings("layers", {"links", "trail", "frames"}) == std::vector<std::string>{"links", "trail"});
  CHECK_THAT(error_of([&] { f.r.optional_strings("layers", {"links", "trails"}); }).what(),
             Contains("output[2].layers[1]") && Contains("did you mean \"trails\"?"));
}

TEST_CASE("sub-tables carry the nested path", "[scene][reader]") {
  Fixture f;
  auto light = f.r.table("light");
  REQUIRE(light);
  CHECK(light->prefix() == "output[2].light");
  const auto e = error_of([&] { light->numbers("color", {}, 3, Range::closed(0, 1)); });
  CHECK(e.key == "output[2].light.color[2]");
  CHECK(e.line == 18);
  CHECK_FALSE(f.r.table("shadow"));
}

TEST_CASE("finish rejects unknown keys with a suggestion", "[scene][reader]") {
  Fixture f;
  f.r.allow({"name", "kind", "fov", "fps", "frames", "count", "loop", "size", "background", "layers", "light"});
  f.r.has("projections");
  const auto e = error_of([&] { f.r.finish(); });
  CHECK(std::string(e.what()) ==
        "scenes/cam.toml:13:1: output[2].projection: unknown key `projection`, did you mean `projections`?");

  Fixture g;
  g.r.allow({"name", "kind", "fov", "fps", "frames", "count", "loop", "projection", "size", "background", "layers"});
  // Nothing close to `light`: the message lists the keys that are known here instead.
  CHECK_THAT(error_of([&] { g.r.finish(); }).what(),
             Contains("unknown key `light` (known keys here: `name`, `kind`"));
  g.r.allow({"light"});
  CHECK_NOTHROW(g.r.finish());
}

TEST_CASE("nearest_word finds typos only", "[scene][reader]") {
  const std::vector<std::string> keys{"mass", "length", "com", "inertia", "stiffness", "damping", "radius"};
  CHECK(cardan::nearest_word("stifness", keys) == "stiffness");
  CHECK(cardan::nearest_word("stiffenss", keys) == "stiffness");
  CHECK(cardan::nearest_word("lenght", keys) == "length");
  CHECK(cardan::nearest_word("Mass", keys) == "mass");
  CHECK_FALSE(cardan::nearest_word("colour", keys));
  CHECK_FALSE(cardan::nearest_word("x", keys));
}

TEST_CASE("format_number round-trips", "[scene][reader]") {
  CHECK(cardan::format_number(-1.0) == "-1");
  CHECK(cardan::format_number(35.005) == "35.005");
  CHECK(std::stod(cardan::format_number(0.1 + 0.2)) == 0.1 + 0.2);
}
