add_executable(cardan_tests_scene
  test_table_reader.cpp
  test_scene.cpp
  test_override.cpp
  test_output_formats.cpp
  test_limits.cpp
)
target_link_libraries(cardan_tests_scene PRIVATE cardan_test_main cardan_scene tomlplusplus::tomlplusplus cardan_options)
target_compile_definitions(cardan_tests_scene PRIVATE TOML_HEADER_ONLY=0)
catch_discover_tests(cardan_tests_scene)
