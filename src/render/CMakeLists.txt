# Two libraries in this folder, on purpose:
#  - cardan_gl: the off-screen GL context, the function loader, program/render-target helpers
#    and the embedded shaders. It needs only OSMesa, so the 2D plots can use it without the
#    simulation stages.
#  - cardan_render: the draw list, camera, GL scene renderer and the animation output.

# Every shaders/*.glsl goes into one generated source (cmake/embed_shaders.cmake). The glob
# re-runs at build time, so a new shader file is picked up without re-running cmake by hand.
file(GLOB CARDAN_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(CARDAN_SHADERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${CARDAN_SHADERS_CPP}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders -DOUTPUT=${CARDAN_SHADERS_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${CARDAN_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding shaders/*.glsl"
  VERBATIM)

add_library(cardan_gl
  gl.cpp
  gl_context.cpp
  gl_util.cpp
  ${CARDAN_SHADERS_CPP}
)
target_include_directories(cardan_gl PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_gl PRIVATE PkgConfig::OSMESA cardan_options)

add_library(cardan_render
  draw_list.cpp
  camera.cpp
  renderer.cpp
  animation.cpp
)
target_include_directories(cardan_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_render
  PUBLIC cardan_gl cardan_model cardan_scene Eigen3::Eigen
  PRIVATE cardan_integrate cardan_image Freetype::Freetype Threads::Threads cardan_options)
