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
