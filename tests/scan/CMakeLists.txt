# cardan_tests_scan: scan files (writing, reading back, merging their shards), the scanmap figure
# (layout without GL; drawn by GL [gl]; as PDF, read back with poppler-utils [vector]).
add_executable(cardan_tests_scan
  test_scan_files.cpp
  test_scanmap.cpp
)
target_link_libraries(cardan_tests_scan PRIVATE cardan_test_main cardan_output cardan_plot cardan_image cardan_scene
                      cardan_runs cardan_gl Catch2::Catch2 cardan_options)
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
