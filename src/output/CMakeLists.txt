# cardan_output: where runs and renders leave the program. CSV files of trajectories, maps and
# sweeps (and merging sweep shards); with GL, the frame sinks (the PNG sequence, with resume and
# provenance), figure files and the whole scene end to end (scene_outputs.hpp).
add_library(cardan_output
  trajectory_csv.cpp
  sweep_csv.cpp
)
target_include_directories(cardan_output PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_output PUBLIC cardan_runs cardan_io PRIVATE cardan_model cardan_scene cardan_options Threads::Threads)
if(CARDAN_WITH_GL)
  target_sources(cardan_output PRIVATE png_sequence.cpp figure_file.cpp scene_outputs.cpp)
  target_link_libraries(cardan_output PUBLIC cardan_render cardan_plot cardan_image cardan_gl)
endif()
