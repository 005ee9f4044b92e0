# cardan_video: animations as mp4 (H.264), webm (VP9) and GIF through FFmpeg's libraries, and
# the container tags of such files read back.
# GLOBAL: the tests decode what it writes with the same libraries.
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavcodec libavformat libswscale libavutil)

add_library(cardan_video
  video_writer.cpp
  video_tags.cpp
  ffmpeg_log.cpp
  palette.cpp
)
target_include_directories(cardan_video PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_video PUBLIC cardan_image PRIVATE PkgConfig::FFMPEG cardan_options)
