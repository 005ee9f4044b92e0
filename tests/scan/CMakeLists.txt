# cardan_tests_scan: scan files (writing, reading back, merging their shards; as CSV and as NumPy
# archives, decoded here), the scanmap figure (layout without GL; drawn by GL [gl]; as PDF, read
# back with poppler-utils [vector]).
find_package(ZLIB REQUIRED)
add_executable(cardan_tests_scan
  test_scan_files.cpp
  test_scan_npz.cpp
  test_scanmap.cpp
  test_scanmap_cells.cpp
)
target_link_libraries(cardan_tests_scan PRIVATE cardan_test_main cardan_output cardan_plot cardan_image cardan_scene
                      cardan_runs cardan_gl Catch2::Catch2 cardan_options ZLIB::ZLIB)
include(${PROJECT_SOURCE_DIR}/cmake/gl_tests.cmake)
cardan_discover_gl_tests(cardan_tests_scan)
catch_discover_tests(cardan_tests_scan TEST_SPEC "[vector]~[gl]" PROPERTIES LABELS vector)
catch_discover_tests(cardan_tests_scan TEST_SPEC "~[gl]~[vector]")

# `cardan scan`, merge, scanmaps and sheet labels through the command line (figures need GL).
if(TARGET cardan)
  add_test(NAME cardan_scan_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scan_cli_test.sh $<TARGET_FILE:cardan> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cardan_scan_cli PROPERTIES LABELS gl TIMEOUT 300)
endif()

# Scan archives (.npz) read by numpy, merged from shards of either format, drawn as scanmaps (GL).
if(TARGET cardan)
  add_test(NAME cardan_scan_npz_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scan_npz_test.sh $<TARGET_FILE:cardan> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cardan_scan_npz_cli PROPERTIES LABELS gl TIMEOUT 300)
  # merge's peak memory against 64 times the cells (real scans).
  add_test(NAME cardan_merge_memory_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/merge_memory_test.sh $<TARGET_FILE:cardan> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cardan_merge_memory_cli PROPERTIES TIMEOUT 300)
endif()
