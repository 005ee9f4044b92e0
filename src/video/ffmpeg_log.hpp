// FFmpeg's log for cardan_video's own files: FFmpeg reports the details of an error (why an
// encoder refused to open, what a demuxer found wrong) only through its log, so a log callback
// (installed once, for the whole process) keeps each thread's last error line, which goes into
// the next error message after av_strerror's text; every other log line is dropped.
#pragma once

#include <string>

namespace cardan::video::detail {

// Installs the callback (once per process).
void install_log_callback();

// Forgets this thread's last error line (before a call whose errors are to be reported).
void clear_log();

// FFmpeg's message for an error code, and the last error line it logged on this thread.
std::string av_message(int err);

}  // namespace cardan::video::detail
