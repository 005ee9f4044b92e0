add_library(cardan_integrate
  integrate.cpp
  errors.cpp
  run_checks.cpp
  poincare.cpp
  time_grid.cpp
  map_compare.cpp
  rosenbrock.cpp
)
# Boost 1.74's uBLAS (under rosenbrock4) calls std::allocator::construct, gone in C++20.
set_source_files_properties(rosenbrock.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
target_include_directories(cardan_integrate PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_integrate PUBLIC cardan_model Boost::headers PRIVATE cardan_options)
