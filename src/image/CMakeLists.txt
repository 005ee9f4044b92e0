pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)

add_library(cardan_image
  png.cpp
  png_encode.cpp
  png_text.cpp
)
target_include_directories(cardan_image PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_image PUBLIC PNG::PNG PRIVATE cardan_io PkgConfig::LIBDEFLATE cardan_options)

# Encoding speed and size against the libpng encoder (a benchmark, not a test):
#   build/src/image/cardan_png_bench [FRAME.png] [--repeat N] [--levels 0,1,6,9] [--filters] [--opaque]
add_executable(cardan_png_bench png_bench.cpp)
target_link_libraries(cardan_png_bench PRIVATE cardan_image PNG::PNG cardan_options)
