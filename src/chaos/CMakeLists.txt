# cardan_chaos: chaos indicators of an orbit from its exact tangent dynamics (no GL): MEGNO,
# the Lyapunov spectrum (Benettin) and its two-trajectory cross-check, and the per-scene-point
# indicator scans call.
add_library(cardan_chaos
  tangent_flow.cpp
  megno.cpp
  lyapunov.cpp
  indicator.cpp
)
target_include_directories(cardan_chaos PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_chaos PUBLIC cardan_integrate cardan_model cardan_scene Eigen3::Eigen PRIVATE cardan_options)
