# cardan_output: where runs and renders leave the program. Frame sinks (the PNG sequence, with
# resume and provenance), figure files, CSV files of trajectories, maps and sweeps (and merging
# sweep shards), and the whole scene end to end (scene_outputs.hpp).
add_library(cardan_output
  trajectory_csv.cpp
  sweep_csv.cpp
  png_sequence.cpp
  figure_file.cpp
  scene_outputs.cpp
)
target_include_directories(cardan_output PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_output PUBLIC cardan_render cardan_plot cardan_runs cardan_io cardan_image cardan_gl
                      PRIVATE cardan_model cardan_options Threads::Threads)
