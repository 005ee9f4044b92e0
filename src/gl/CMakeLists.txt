# cardan_gl: the only code that touches OpenGL's platform layer. The off-screen context (EGL or
# OSMesa, whichever the top-level CMakeLists found), the function loader, programs and render
# targets, the embedded shaders, and text (src/text's layouts drawn from glyph atlas textures).
# The 3D renderer (src/render) and the 2D plots (src/plot) both draw through it.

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
  context.cpp
  objects.cpp
  text.cpp
  ${CARDAN_SHADERS_CPP}
)
target_include_directories(cardan_gl PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_gl PUBLIC cardan_text PRIVATE cardan_options)
# CARDAN_GL_EGL / CARDAN_GL_OSMESA: 1 when that backend is compiled in, else 0 (context.cpp).
if(CARDAN_HAVE_EGL)
  target_sources(cardan_gl PRIVATE egl.cpp)
  target_link_libraries(cardan_gl PRIVATE PkgConfig::EGL)
endif()
if(CARDAN_HAVE_OSMESA)
  target_sources(cardan_gl PRIVATE osmesa.cpp)
  target_link_libraries(cardan_gl PRIVATE PkgConfig::OSMESA)
endif()
target_compile_definitions(cardan_gl PRIVATE CARDAN_GL_EGL=$<BOOL:${CARDAN_HAVE_EGL}>
                                             CARDAN_GL_OSMESA=$<BOOL:${CARDAN_HAVE_OSMESA}>)
