add_library(cardan_image
  png.cpp
)
target_include_directories(cardan_image PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_image PUBLIC PNG::PNG PRIVATE cardan_options)
