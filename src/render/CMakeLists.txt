# cardan_render: the draw list, camera, GL scene renderer and the animation output (GL through src/gl).
add_library(cardan_render
  draw_list.cpp
  camera.cpp
  renderer.cpp
  animation.cpp
)
target_include_directories(cardan_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_render
  PUBLIC cardan_gl cardan_text cardan_model cardan_scene Eigen3::Eigen
  PRIVATE cardan_integrate cardan_image cardan_io Threads::Threads cardan_options)
