add_executable(cardan_tests_rk
  test_tableaus.cpp
  test_steppers.cpp
  test_double_link.cpp
)
target_link_libraries(cardan_tests_rk PRIVATE cardan_test_main cardan_integrate Catch2::Catch2 cardan_options)
catch_discover_tests(cardan_tests_rk)

# Work-precision benchmark on the paper's double link (not a test): cardan_bench_rk [--quick]
add_executable(cardan_bench_rk bench_double_link.cpp)
target_link_libraries(cardan_bench_rk PRIVATE cardan_integrate cardan_options)
