add_executable(cardan_tests_scene
  test_table_reader.cpp
  test_scene.cpp
  test_override.cpp
)
target_link_libraries(cardan_tests_scene PRIVATE cardan_test_main cardan_scene cardan_options)
catch_discover_tests(cardan_tests_scene)
