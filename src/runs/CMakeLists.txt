# cardan_runs: each point of a scene compiled once and integrated once on the merge of the grids
# its outputs need (runs.hpp); the cells of a scan, each through the chaos indicator (scan.hpp).
add_library(cardan_runs
  runs.cpp
  scan.cpp
)
target_include_directories(cardan_runs PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_runs PUBLIC cardan_integrate cardan_model cardan_scene cardan_chaos PRIVATE cardan_io cardan_options)
