# cardan_text: label markup (UTF-8, Greek names, sub/superscripts), column names as symbols and
# units, and FreeType glyphs laid out and packed into atlases. No GL: the 3D labels and the
# figures (GL and vector) draw from the same layouts.
add_library(cardan_text
  text.cpp
)
target_include_directories(cardan_text PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_text PUBLIC Freetype::Freetype PRIVATE cardan_options)
