# The scene loader: TOML text -> SceneSpec, plus the table reader other stages use for their tables.
# toml++ is compiled once (toml_impl.cpp) instead of in every includer; TOML_HEADER_ONLY=0 is
# PUBLIC so that every target including <toml++/toml.h> through this library agrees on it.
add_library(cardan_scene
  toml_impl.cpp
  error.cpp
  table_reader.cpp
  override.cpp
  scene.cpp
)
target_include_directories(cardan_scene PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(cardan_scene PUBLIC TOML_HEADER_ONLY=0)
target_link_libraries(cardan_scene PUBLIC tomlplusplus::tomlplusplus PRIVATE cardan_options)
