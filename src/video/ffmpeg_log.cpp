#include "video/ffmpeg_log.hpp"

#include <cstdarg>
#include <cstring>
#include <mutex>

extern "C" {
#include <libavutil/error.h>
#include <libavutil/log.h>
}

namespace cardan::video::detail {

namespace {

thread_local char last_log_line[512];

// av_log callback: keeps the last error line of this thread, drops everything else.
void keep_errors(void* avcl, int level, const char* fmt, va_list args) {
  if (level > AV_LOG_ERROR) return;
  int print_prefix = 1;
  av_log_format_line2(avcl, level, fmt, args, last_log_line, sizeof last_log_line, &print_prefix);
  const std::size_t n = std::strlen(last_log_line);
  if (n > 0 && last_log_line[n - 1] == '\n') last_log_line[n - 1] = 0;
}

}  // namespace

void install_log_callback() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_callback(keep_errors); });
}

void clear_log() { last_log_line[0] = 0; }

std::string av_message(int err) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(err, text, sizeof text);
  std::string message = text;
  if (last_log_line[0] != 0) message += " (" + std::string(last_log_line) + ")";
  last_log_line[0] = 0;
  return message;
}

}  // namespace cardan::video::detail
