# cardan_plot: 2D figures (text, ticks, layout as plain data; the GL backend draws them).
add_library(cardan_plot
  text.cpp
  ticks.cpp
  figure.cpp
  layout.cpp
)
target_include_directories(cardan_plot PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_plot PUBLIC Freetype::Freetype PRIVATE cardan_options)
