// The keys that choose an output's files: video, frames and quality of animations, format of
// figures (and of [figure]); their checks, and their canonical lines, which appear only when the
// keys are used, so that the scenes written before them keep their fingerprints.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "scene/canonical.hpp"
#include "scene/scene.hpp"

using cardan::FigureFormat;
using cardan::SceneError;
using cardan::SceneSpec;
using cardan::VideoType;
using Catch::Matchers::Contains;

namespace {

const std::string base = R"([model]
omega = 0.5
[[model.link]]
mass = 1
length = 1
inertia = [0.1, 0.1, 0.1]
[initial]
phi = [0.3]
theta = [0.2]
[poincare]
periods = 10
)";

// A scene with one animation and one figure; `animation` and `figure` are extra lines of each.
std::string scene(const std::string& animation, const std::string& figure = "", const std::string& top = "") {
  return base + top + "[[output]]\nname = \"a\"\nkind = \"animation\"\n" + animation + "\n[[output]]\nname = \"f\"\nkind = \"phase\"\n" +
         figure + "\n";
}

SceneSpec parse(const std::string& text) { return cardan::parse_scene(text, "scenes/test.toml", {}); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const SceneError& e) {
    return e.what();
  }
  FAIL("the scene was accepted");
  return "";
}

std::vector<std::string> lines_with(const SceneSpec& s, const std::string& part) {
  std::vector<std::string> out;
  for (const std::string& l : cardan::canonical_lines(s))
    if (l.find(part) != std::string::npos) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("video: a name or a list, frames default to true without a video, false with one", "[scene][formats]") {
  const SceneSpec none = parse(scene(""));
  CHECK(none.outputs[0].animation.videos.empty());
  CHECK(none.outputs[0].animation.png_frames);
  CHECK_FALSE(none.outputs[0].animation.quality);

  const SceneSpec one = parse(scene("video = \"mp4\""));
  CHECK(one.outputs[0].animation.videos == std::vector<VideoType>{VideoType::mp4});
  CHECK_FALSE(one.outputs[0].animation.png_frames);

  const SceneSpec list = parse(scene("video = [\"webm\", \"gif\", \"mp4\"]\nframes = true\nquality = 30\nfps = 25"));
  CHECK(list.outputs[0].animation.videos == std::vector<VideoType>{VideoType::webm, VideoType::gif, VideoType::mp4});
  CHECK(list.outputs[0].animation.png_frames);
  CHECK(list.outputs[0].animation.quality == 30);
}

TEST_CASE("video keys are checked with the output's file, line and key", "[scene][formats][errors]") {
  CHECK_THAT(error_of(scene("video = \"mp5\"")), Contains("scenes/test.toml:") && Contains("output[0].video: unknown value \"mp5\", did you mean \"mp4\"?"));
  CHECK_THAT(error_of(scene("video = [\"mp4\", \"mp4\"]")), Contains("output[0].video: names \"mp4\" twice"));
  CHECK_THAT(error_of(scene("video = []")), Contains("output[0].video: names nothing"));
  CHECK_THAT(error_of(scene("video = 3")), Contains("output[0].video: expected a name or a list of names, got an integer"));
  CHECK_THAT(error_of(scene("frames = false")), Contains("output[0].frames: is false and there is no video"));
  CHECK_THAT(error_of(scene("quality = 20")), Contains("output[0].quality: is the CRF of a video"));
  CHECK_THAT(error_of(scene("video = \"gif\"\nquality = 20")), Contains("output[0].quality: a GIF has no quality setting"));
  CHECK_THAT(error_of(scene("video = \"mp4\"\nquality = 52")), Contains("output[0].quality: is 52: mp4 (H.264) takes a CRF of 0..51"));
  CHECK_THAT(error_of(scene("video = \"webm\"\nquality = 64")), Contains("output[0].quality: must be >= 0 and <= 63 (got 64)"));
  CHECK(parse(scene("video = \"webm\"\nquality = 63")).outputs[0].animation.quality == 63);
  CHECK_THAT(error_of(scene("video = \"gif\"\nfps = 60")), Contains("output[0].fps: is 60 fps: a GIF plays at most 50 fps"));
  CHECK_THAT(error_of(scene("video = \"mp4\"\nfps = 2000")), Contains("output[0].fps: is 2000 fps: a video file plays at most 1000 fps"));
  // The line of the key.
  const std::string e = error_of(scene("video = \"mp4\"\nquality = 52"));
  CHECK_THAT(e, Contains("scenes/test.toml:" + std::to_string(std::count(base.begin(), base.end(), '\n') + 5) + ":"));
}

TEST_CASE("figure format: a name or a list, per figure or for all in [figure]", "[scene][formats]") {
  CHECK(parse(scene("")).outputs[1].figure.style.formats == std::vector<FigureFormat>{FigureFormat::png});
  CHECK(parse(scene("", "format = \"pdf\"")).outputs[1].figure.style.formats == std::vector<FigureFormat>{FigureFormat::pdf});
  const SceneSpec top = parse(scene("", "", "[figure]\nformat = [\"svg\", \"png\"]\n"));
  CHECK(top.outputs[1].figure.style.formats == std::vector<FigureFormat>{FigureFormat::svg, FigureFormat::png});
  const SceneSpec own = parse(scene("", "format = \"pdf\"", "[figure]\nformat = [\"svg\", \"png\"]\n"));
  CHECK(own.outputs[1].figure.style.formats == std::vector<FigureFormat>{FigureFormat::pdf});
  CHECK_THAT(error_of(scene("", "format = \"eps\"")), Contains("output[1].format: unknown value \"eps\""));
  CHECK_THAT(error_of(scene("", "format = [\"pdf\", \"pdf\"]")), Contains("output[1].format: names \"pdf\" twice"));
  CHECK_THAT(error_of(scene("", "", "[figure]\nformat = \"jpg\"\n")), Contains("figure.format: unknown value \"jpg\""));
  CHECK_THAT(error_of(scene("format = \"pdf\"")), Contains("output[0].format: unknown key"));
}

TEST_CASE("the new keys add canonical lines only when used, so old scenes keep their fingerprints", "[scene][formats]") {
  const SceneSpec plain = parse(scene(""));
  CHECK(lines_with(plain, ".video").empty());
  CHECK(lines_with(plain, ".frames").empty());
  CHECK(lines_with(plain, ".quality").empty());
  CHECK(lines_with(plain, ".format").empty());
  const std::string fp = cardan::fingerprint(cardan::canonical_lines(plain));
  // The defaults written out are the same scene.
  CHECK(cardan::fingerprint(cardan::canonical_lines(parse(scene("frames = true", "format = \"png\"")))) == fp);
  CHECK(cardan::fingerprint(cardan::canonical_lines(parse(scene("", "", "[figure]\nformat = [\"png\"]\n")))) == fp);

  const SceneSpec used = parse(scene("video = [\"mp4\", \"gif\"]\nquality = 18", "format = [\"pdf\", \"png\"]"));
  CHECK(lines_with(used, ".video") == std::vector<std::string>{"output[0].video = [\"mp4\", \"gif\"]"});
  CHECK(lines_with(used, ".frames") == std::vector<std::string>{"output[0].frames = false"});
  CHECK(lines_with(used, ".quality") == std::vector<std::string>{"output[0].quality = 18"});
  CHECK(lines_with(used, ".format") == std::vector<std::string>{"output[1].format = [\"pdf\", \"png\"]"});
  CHECK(cardan::fingerprint(cardan::canonical_lines(used)) != fp);
  CHECK(cardan::fingerprint(cardan::canonical_lines(parse(scene("video = \"mp4\"\nframes = true")))) !=
        cardan::fingerprint(cardan::canonical_lines(parse(scene("video = \"mp4\"")))));
}
