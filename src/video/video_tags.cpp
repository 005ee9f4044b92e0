// The tags of an opened file: avformat_open_input reads the container's header (mp4's moov,
// which +faststart puts first; Matroska's Tags through its SeekHead; a GIF's extensions before the
// first image), which is where every format keeps its global tags; no packet is decoded.
#include "video/video_tags.hpp"

#include <cctype>

extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
}

#include "video/ffmpeg_log.hpp"
#include "video/video_writer.hpp"

namespace cardan::video {

std::vector<std::pair<std::string, std::string>> read_video_tags(const std::filesystem::path& path) {
  detail::install_log_callback();
  detail::clear_log();
  AVFormatContext* format = nullptr;
  const int err = avformat_open_input(&format, path.c_str(), nullptr, nullptr);
  if (err < 0) throw VideoError("cannot read the tags of '" + path.string() + "': " + detail::av_message(err));
  std::vector<std::pair<std::string, std::string>> tags;
  for (const AVDictionaryEntry* e = nullptr; (e = av_dict_get(format->metadata, "", e, AV_DICT_IGNORE_SUFFIX));)
    tags.emplace_back(e->key, e->value);
  avformat_close_input(&format);
  return tags;
}

std::string tag_value(const std::vector<std::pair<std::string, std::string>>& tags, std::string_view key) {
  const auto same = [](std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
    return true;
  };
  for (const auto& [k, v] : tags)
    if (same(k, key)) return v;
  return "";
}

}  // namespace cardan::video
