add_executable(cardan_tests_sim
  test_dynamics.cpp
  test_tangent.cpp
  test_variational.cpp
  test_integrate.cpp
  test_poincare.cpp
  test_reference.cpp
  test_hard.cpp
  test_map_compare.cpp
  test_lanes.cpp
  test_ensemble.cpp
  test_limits.cpp
)
target_link_libraries(cardan_tests_sim PRIVATE cardan_test_main cardan_runs cardan_integrate cardan_output cardan_io Catch2::Catch2 cardan_options)
target_compile_definitions(cardan_tests_sim PRIVATE CARDAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(cardan_tests_sim)

add_test(NAME cardan_sweep_merge_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_merge_test.sh $<TARGET_FILE:cardan> ${PROJECT_SOURCE_DIR})

# Nothing lost, nothing mixed: merge refuses parts that do not belong, interrupted runs leave no
# temporary, read-only outputs are kept, usage errors exit 2 with a did-you-mean.
add_test(NAME cardan_integrity_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integrity_test.sh $<TARGET_FILE:cardan> ${PROJECT_SOURCE_DIR})
set_tests_properties(cardan_integrity_cli PROPERTIES TIMEOUT 300)

# The AVX2 lane units export no code but their factories (lanes_symbols_test.sh says why).
if(CARDAN_AVX2_LANES)
  add_test(NAME cardan_lanes_avx2_symbols
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lanes_symbols_test.sh $<TARGET_OBJECTS:cardan_model_avx2>
                   $<TARGET_OBJECTS:cardan_integrate_avx2>)
endif()

# `cardan sweep` at CARDAN_LANES=1, 2 and 4: the same bytes (skipped, 77, without AVX2 for width 4).
add_test(NAME cardan_ensemble_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_cli_test.sh $<TARGET_FILE:cardan>)
set_tests_properties(cardan_ensemble_cli PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Refused up front: memory beyond the budget (ulimit -v), more steps than the budget, a mass matrix
# double precision cannot factor, frame buffers beyond the budget; each names its key.
add_test(NAME cardan_limits_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/limits_test.sh $<TARGET_FILE:cardan> ${PROJECT_SOURCE_DIR})
set_tests_properties(cardan_limits_cli PROPERTIES TIMEOUT 120)
