add_executable(cardan_tests_chaos
  test_megno.cpp
  test_lyapunov.cpp
)
target_link_libraries(cardan_tests_chaos PRIVATE cardan_test_main cardan_chaos cardan_integrate cardan_scene Catch2::Catch2 cardan_options)
catch_discover_tests(cardan_tests_chaos)
