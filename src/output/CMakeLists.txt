# cardan_output: where runs and renders leave the program. CSV files of trajectories, maps,
# sweeps and scans (and merging their shards; scans also as NumPy .npz), reading a PDF's record back; with GL, the frame sinks (the PNG
# sequence, with resume and provenance; videos; a fan-out to several), figure sinks (PNG, PDF, SVG)
# and the whole scene end to end (scene_outputs.hpp), basin figures and movies among them (basin_data.hpp).
find_package(ZLIB REQUIRED)
add_library(cardan_output
  trajectory_csv.cpp
  sweep_csv.cpp
  scan_csv.cpp
  npz.cpp
  scan_npz.cpp
  merge.cpp
  pdf_info.cpp
)
target_include_directories(cardan_output PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_output PUBLIC cardan_runs cardan_io PRIVATE cardan_model cardan_scene cardan_options
                      Threads::Threads ZLIB::ZLIB)
if(CARDAN_WITH_GL)
  target_sources(cardan_output PRIVATE png_sequence.cpp video_sink.cpp frame_fan_out.cpp figure_file.cpp scene_outputs.cpp
                 basin_data.cpp)
  target_link_libraries(cardan_output PUBLIC cardan_render cardan_plot cardan_image cardan_gl cardan_video cardan_basins)
endif()
