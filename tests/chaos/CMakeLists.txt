add_executable(cardan_tests_chaos
  test_megno.cpp
  test_lyapunov.cpp
  test_lyapunov_cli.cpp
)
target_link_libraries(cardan_tests_chaos PRIVATE cardan_test_main cardan_chaos cardan_integrate cardan_scene Catch2::Catch2 cardan_options)
# The command-line tests run the cardan binary.
add_dependencies(cardan_tests_chaos cardan)
target_compile_definitions(cardan_tests_chaos PRIVATE CARDAN_BINARY="$<TARGET_FILE:cardan>" CARDAN_WITH_GL=$<BOOL:${CARDAN_WITH_GL}>)
catch_discover_tests(cardan_tests_chaos)
