# The scene loader: TOML text -> SceneSpec, complete and typed; the canonical form and fingerprint
# of a resolved scene; the keys sweeps and scans set. toml++ is compiled once (toml_impl.cpp) and
# appears nowhere outside this folder: other stages see plain structs, and other TOML files
# (hash libraries) are read through TomlDocument / TableReader.
add_library(cardan_scene
  toml_impl.cpp
  error.cpp
  table_reader.cpp
  override.cpp
  color.cpp
  scene.cpp
  chain_limits.cpp
  read_outputs.cpp
  parameters.cpp
  canonical.cpp
)
target_include_directories(cardan_scene PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(cardan_scene PRIVATE TOML_HEADER_ONLY=0)
target_link_libraries(cardan_scene PUBLIC cardan_io PRIVATE cardan_text tomlplusplus::tomlplusplus cardan_options)
