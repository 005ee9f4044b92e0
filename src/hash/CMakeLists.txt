add_library(cardan_hash
  pillow.cpp
  dct.cpp
  imagehash.cpp
  hash_file.cpp
  library.cpp
  compare.cpp
  report.cpp
)
target_include_directories(cardan_hash PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_hash PUBLIC cardan_image cardan_io PRIVATE cardan_scene cardan_options)  # cardan_scene: its TOML reader
