# cardan_basins: attractors of a damped, driven chain on its stroboscopic map, and the fractions
# of a plane of starts (the scene's [scan]) that reach each (no GL).
add_library(cardan_basins
  state_metric.cpp
  strobe_map.cpp
  settle.cpp
  periodic_orbit.cpp
  catalogue.cpp
  basins.cpp
  uncertainty.cpp
  shard_file.cpp
)
target_include_directories(cardan_basins PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_basins PUBLIC cardan_chaos cardan_integrate cardan_model cardan_scene cardan_io Eigen3::Eigen
                      PRIVATE cardan_runs cardan_options)
