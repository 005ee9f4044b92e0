pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)

add_library(cardan_image
  png.cpp
  png_encode.cpp
  png_text.cpp
)
target_include_directories(cardan_image PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_image PUBLIC PNG::PNG PRIVATE PkgConfig::LIBDEFLATE cardan_options)
