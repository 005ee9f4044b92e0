add_executable(cardan_tests_hash
  test_sha256.cpp
  test_png.cpp
  test_imagehash.cpp
)
target_link_libraries(cardan_tests_hash PRIVATE cardan_test_main cardan_hash cardan_image cardan_options)
target_compile_definitions(cardan_tests_hash PRIVATE CARDAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(cardan_tests_hash)

# `cardan hash` end to end: good files, bad files, exit status (needs the app).
if(TARGET cardan)
  add_test(NAME cardan_hash_cli
           COMMAND ${CMAKE_COMMAND} -DCARDAN=$<TARGET_FILE:cardan>
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
endif()
