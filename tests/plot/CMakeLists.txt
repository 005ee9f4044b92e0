# cardan_tests_plot: text, ticks and layout (no GL), and drawn figures (tagged [gl]); PDF and SVG
# figures (tagged [vector]) are read back with poppler-utils and libxml2-utils.
add_executable(cardan_tests_plot
  test_text.cpp
  test_ticks.cpp
  test_layout.cpp
  test_gl_plot.cpp
  test_figure_output.cpp
  test_overlay.cpp
  test_vector_plot.cpp
  test_figure_files.cpp
)
find_package(ZLIB REQUIRED)
target_link_libraries(cardan_tests_plot PRIVATE cardan_test_main cardan_output cardan_plot cardan_hash cardan_scene cardan_runs
                      Catch2::Catch2 cardan_options ZLIB::ZLIB)
target_compile_definitions(cardan_tests_plot PRIVATE CARDAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# With both GL backends compiled in: the two side by side, down to the bytes of frames and figures.
if(CARDAN_HAVE_EGL AND CARDAN_HAVE_OSMESA)
  target_sources(cardan_tests_plot PRIVATE test_backends.cpp)
  target_link_libraries(cardan_tests_plot PRIVATE cardan_render cardan_output)
  catch_discover_tests(cardan_tests_plot TEST_SPEC "[backends]" PROPERTIES LABELS gl)
endif()
# GL tests carry the ctest label gl (ctest -L gl) and run once per GL backend, as in tests/gfx.
include(${PROJECT_SOURCE_DIR}/cmake/gl_tests.cmake)
cardan_discover_gl_tests(cardan_tests_plot)
# PDF/SVG tests that need no GL carry the label vector (ctest -L vector).
catch_discover_tests(cardan_tests_plot TEST_SPEC "[vector]~[gl]" PROPERTIES LABELS vector)
catch_discover_tests(cardan_tests_plot TEST_SPEC "~[gl]~[vector]")
