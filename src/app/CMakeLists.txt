add_executable(cardan
  main.cpp
  cli.cpp
  cmd_simulate.cpp
  cmd_sweep.cpp
  cmd_lyapunov.cpp
  cmd_attractors.cpp
  cmd_scan.cpp
  cmd_hash.cpp
  cmd_info.cpp
  cmd_bench.cpp
  bench_rhs.cpp
  bench_workprecision.cpp
  bench_maps.cpp
  bench_ensemble.cpp
  bench_lyapunov.cpp
  cmd_slurm.cpp
)
target_link_libraries(cardan PRIVATE cardan_basins cardan_chaos cardan_output cardan_hash cardan_image cardan_video cardan_io cardan_runs cardan_integrate
                      cardan_scene cardan_model CLI11::CLI11 Threads::Threads cardan_options)
# The commands that draw (and --gl), only with GL.
if(CARDAN_WITH_GL)
  target_sources(cardan PRIVATE cmd_render.cpp cmd_figure.cpp cmd_check.cpp render_hashes.cpp global_options.cpp)
  target_link_libraries(cardan PRIVATE cardan_plot cardan_render cardan_gl)
endif()
target_compile_definitions(cardan PRIVATE CARDAN_WITH_GL=$<BOOL:${CARDAN_WITH_GL}>)
set_target_properties(cardan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
