add_library(cardan_io
  atomic_file.cpp
  trajectory_csv.cpp
)
target_include_directories(cardan_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_io PUBLIC cardan_model PRIVATE cardan_options)
