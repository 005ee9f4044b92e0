# Golden image tests: every scene rendered small and checked against tests/golden/<name>.hashes
# with `cardan check` (see golden.sh; re-bless with tests/golden/bless.sh BUILD_DIR).
if(TARGET cardan)
  execute_process(COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden.sh cardan list
                  OUTPUT_VARIABLE CARDAN_GOLDEN_NAMES OUTPUT_STRIP_TRAILING_WHITESPACE)
  separate_arguments(CARDAN_GOLDEN_NAMES)
  foreach(name IN LISTS CARDAN_GOLDEN_NAMES)
    add_test(NAME golden_${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden.sh $<TARGET_FILE:cardan> check ${name}
                     ${CMAKE_CURRENT_BINARY_DIR}/${name})
    set_tests_properties(golden_${name} PROPERTIES LABELS "golden;gl" TIMEOUT 120)
  endforeach()
endif()

# The check and render commands end to end (check_pixels: --baseline-dir and --report across machines),
# --resume after an interruption, unwritable and full outputs.
if(TARGET cardan)
  foreach(t check_cli check_pixels resume full_disk)
    add_test(NAME cardan_${t}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.sh $<TARGET_FILE:cardan> ${CMAKE_CURRENT_BINARY_DIR}/${t})
    set_tests_properties(cardan_${t} PROPERTIES LABELS gl TIMEOUT 300)
  endforeach()
endif()
