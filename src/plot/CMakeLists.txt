# cardan_plot: 2D figures. Text, ticks and layout are plain data (no GL); gl_plot.cpp is the
# only file that draws, on the shared context of cardan_gl (shaders/plot_*.glsl); vector_plot.cpp
# writes the same DrawList as PDF or SVG through cairo.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo-pdf cairo-svg cairo-ft)
add_library(cardan_plot
  ticks.cpp
  figure.cpp
  layout.cpp
  gl_plot.cpp
  figure_output.cpp
  overlay.cpp
  vector_plot.cpp
)
target_include_directories(cardan_plot PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_plot PUBLIC cardan_text cardan_gl cardan_image cardan_scene cardan_runs PRIVATE cardan_integrate cardan_model cardan_io cardan_options PkgConfig::CAIRO)

# The figure-drawing benchmark of issue 5 (nine panels, 35000 points each, 3000x2000 px).
add_executable(cardan_plot_bench bench_main.cpp)
target_link_libraries(cardan_plot_bench PRIVATE cardan_plot cardan_gl cardan_image cardan_options)
