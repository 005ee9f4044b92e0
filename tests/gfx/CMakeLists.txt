# cardan_tests_gfx: the draw list and camera on their own (no GL), and rendered frames and
# animations (tagged [gl]; registered with the ctest label "gl", once per GL backend: ctest -L gl).
add_executable(cardan_tests_gfx
  test_draw_list.cpp
  test_camera.cpp
  test_gl.cpp
  test_animation.cpp
)
target_link_libraries(cardan_tests_gfx PRIVATE cardan_test_main cardan_output cardan_runs cardan_render cardan_gl cardan_scene cardan_model
                      cardan_integrate cardan_image Catch2::Catch2 cardan_options)
target_compile_definitions(cardan_tests_gfx PRIVATE CARDAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           CARDAN_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
include(${PROJECT_SOURCE_DIR}/cmake/gl_tests.cmake)
cardan_discover_gl_tests(cardan_tests_gfx)
catch_discover_tests(cardan_tests_gfx TEST_SPEC "~[gl]")
