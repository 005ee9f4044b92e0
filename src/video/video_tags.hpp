// The container tags of a video file (mp4, webm, gif), read back with libavformat: what
// VideoOptions::tags wrote (video_writer.hpp says which keys each format keeps), and whatever
// else the file carries (mp4's major_brand, ...). `cardan info` reads a video's provenance here.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cardan::video {

// The file's global tags, key and value, in the demuxer's order. Keys are as stored: Matroska
// upper-cases them (a "comment" tag comes back as "COMMENT"), mp4 and gif keep lower case.
// Throws VideoError naming the file when libavformat cannot open it.
std::vector<std::pair<std::string, std::string>> read_video_tags(const std::filesystem::path& path);

// The value of `key` (ASCII case ignored) in `tags`, or "".
std::string tag_value(const std::vector<std::pair<std::string, std::string>>& tags, std::string_view key);

}  // namespace cardan::video
