add_executable(cardan_tests_hash
  test_sha256.cpp
  test_png.cpp
  test_png_encode.cpp
  test_png_text.cpp
  test_imagehash.cpp
  test_library.cpp
  test_compare.cpp
  test_report.cpp
)
target_link_libraries(cardan_tests_hash PRIVATE cardan_test_main cardan_hash cardan_image cardan_options)
target_compile_definitions(cardan_tests_hash PRIVATE CARDAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Files written by the encoder are also decoded by Pillow where Debian's python3-pil is installed
# (it is in .ci/packages.txt); the test case "[pillow]" exists only then.
execute_process(COMMAND /usr/bin/python3 -c "import PIL" RESULT_VARIABLE CARDAN_PILLOW_MISSING
                OUTPUT_QUIET ERROR_QUIET)
if(CARDAN_PILLOW_MISSING EQUAL 0)
  target_compile_definitions(cardan_tests_hash PRIVATE CARDAN_PILLOW_PYTHON="/usr/bin/python3")
else()
  message(STATUS "cardan: /usr/bin/python3 has no PIL; the Pillow decoding test is left out")
endif()
catch_discover_tests(cardan_tests_hash)

# `cardan hash` end to end: good files, bad files, exit status (needs the app).
if(TARGET cardan)
  add_test(NAME cardan_hash_cli
           COMMAND ${CMAKE_COMMAND} -DCARDAN=$<TARGET_FILE:cardan>
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
endif()

# Fuzzing the PNG reader (clang with -DCARDAN_FUZZ=ON); run by hand or from .ci/run:
#   build/tests/hash/cardan_fuzz_png -max_total_time=60 CORPUS tests/hash/fixtures
if(CARDAN_FUZZ)
  add_executable(cardan_fuzz_png fuzz_png.cpp)
  target_link_libraries(cardan_fuzz_png PRIVATE cardan_hash cardan_image cardan_options)
  target_compile_options(cardan_fuzz_png PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=unreachable)
  target_link_options(cardan_fuzz_png PRIVATE -fsanitize=fuzzer,address,undefined)
  # The scene loader (seeded with scenes/**/*.toml by .ci/hardening).
  add_executable(cardan_fuzz_scene fuzz_scene.cpp)
  target_link_libraries(cardan_fuzz_scene PRIVATE cardan_scene cardan_options)
  target_compile_options(cardan_fuzz_scene PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=unreachable)
  target_link_options(cardan_fuzz_scene PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
