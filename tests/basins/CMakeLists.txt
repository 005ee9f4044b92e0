add_executable(cardan_tests_basins
  test_metric.cpp
  test_rest.cpp
  test_governor.cpp
  test_swing.cpp
  test_verdicts.cpp
  test_attractors_cli.cpp
  test_uncertainty.cpp
  test_lanes.cpp
)
target_link_libraries(cardan_tests_basins PRIVATE cardan_test_main cardan_basins cardan_integrate cardan_scene cardan_io
                      Catch2::Catch2 cardan_options)
# The command-line test runs the cardan binary.
add_dependencies(cardan_tests_basins cardan)
target_compile_definitions(cardan_tests_basins PRIVATE CARDAN_BINARY="$<TARGET_FILE:cardan>" CARDAN_WITH_GL=$<BOOL:${CARDAN_WITH_GL}>)
catch_discover_tests(cardan_tests_basins)

# Basins in a scene's outputs: the figure, the movie and its colours (GL).
if(CARDAN_WITH_GL)
  add_executable(cardan_tests_basin_outputs test_basin_outputs.cpp)
  target_link_libraries(cardan_tests_basin_outputs PRIVATE cardan_test_main cardan_output cardan_basins cardan_image
                        cardan_scene Catch2::Catch2 cardan_options)
  add_dependencies(cardan_tests_basin_outputs cardan)
  target_compile_definitions(cardan_tests_basin_outputs PRIVATE CARDAN_BINARY="$<TARGET_FILE:cardan>")
  catch_discover_tests(cardan_tests_basin_outputs)
endif()
