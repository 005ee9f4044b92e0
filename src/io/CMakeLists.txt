# cardan_io: the ground floor every stage stands on: files written atomically (and cleaned up on
# interruption), numbers as text, JSON (nlohmann), provenance records, SHA-256, the version,
# and what the machine and process are doing. Depends on nothing else of cardan.
find_package(nlohmann_json 3 REQUIRED)
set(CARDAN_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_version.cpp)
add_custom_target(cardan_version_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DOUTPUT=${CARDAN_VERSION_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CARDAN_VERSION_CPP}
  COMMENT "Stamping the cardan version (git describe)"
  VERBATIM)
add_library(cardan_io
  atomic_file.cpp
  format.cpp
  json.cpp
  provenance.cpp
  sha256.cpp
  system.cpp
  version.cpp
  ${CARDAN_VERSION_CPP}
)
add_dependencies(cardan_io cardan_version_stamp)
target_include_directories(cardan_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_io PUBLIC nlohmann_json::nlohmann_json PRIVATE cardan_options)
