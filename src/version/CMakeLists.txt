# cardan_version: version/version.hpp, with the git description of the tree taken at every build.
find_program(CARDAN_GIT git)
set(CARDAN_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(cardan_version_source
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in -DOUTPUT=${CARDAN_VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT=${CARDAN_GIT}
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CARDAN_VERSION_CPP}
  VERBATIM)
add_library(cardan_version ${CARDAN_VERSION_CPP})
add_dependencies(cardan_version cardan_version_source)
target_include_directories(cardan_version PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_version PRIVATE cardan_options)
