# cardan_tests_video: videos written by cardan_video, decoded back with FFmpeg's libraries.
add_executable(cardan_tests_video
  test_video.cpp
  decode.cpp
)
target_link_libraries(cardan_tests_video PRIVATE cardan_test_main cardan_video cardan_image PkgConfig::FFMPEG cardan_options)
catch_discover_tests(cardan_tests_video TEST_PREFIX "video/" PROPERTIES TIMEOUT 300)

# Encoding speed against a PNG sequence (not a test): cardan_bench_video [--frames N] [--runs R]
add_executable(cardan_bench_video bench_video.cpp decode.cpp)
target_link_libraries(cardan_bench_video PRIVATE cardan_video cardan_image PkgConfig::FFMPEG Threads::Threads cardan_options)

# The rest draws (render_scene, GL): left out of a build without GL.
if(NOT CARDAN_WITH_GL)
  return()
endif()

# cardan_tests_video_sink: animations of a real scene through output::render_scene into videos
# and PNG frames at once, decoded back and compared frame by frame ([gl]: once per GL backend).
add_executable(cardan_tests_video_sink
  test_video_sink.cpp
  decode.cpp
)
target_link_libraries(cardan_tests_video_sink PRIVATE cardan_test_main cardan_output cardan_video cardan_scene cardan_image
                      PkgConfig::FFMPEG cardan_options)
target_compile_definitions(cardan_tests_video_sink PRIVATE CARDAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(${PROJECT_SOURCE_DIR}/cmake/gl_tests.cmake)
cardan_discover_gl_tests(cardan_tests_video_sink)
catch_discover_tests(cardan_tests_video_sink TEST_SPEC "~[gl]" TEST_PREFIX "video_sink/")

# Videos and vector figures through the command line: render, info, --write-hashes, check,
# an interrupted video, cardan figure (formats_cli_test.sh says what it checks).
if(TARGET cardan)
  add_test(NAME cardan_formats_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/formats_cli_test.sh $<TARGET_FILE:cardan> ${CMAKE_CURRENT_BINARY_DIR}/formats_cli)
  set_tests_properties(cardan_formats_cli PROPERTIES LABELS gl TIMEOUT 300)
endif()
