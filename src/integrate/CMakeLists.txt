add_library(cardan_integrate
  integrate.cpp
  run_checks.cpp
  ensemble.cpp
  tangent_system.cpp
  lane_steppers_sse2.cpp
  poincare.cpp
  time_grid.cpp
  map_compare.cpp
  rosenbrock.cpp
)
# Boost 1.74's uBLAS (under rosenbrock4) calls std::allocator::construct, gone in C++20.
set_source_files_properties(rosenbrock.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
target_include_directories(cardan_integrate PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_integrate PUBLIC cardan_model Boost::headers PRIVATE cardan_options)
# The AVX2 lane steppers as an object library of their own, so tests can read its symbols.
if(CARDAN_AVX2_LANES)
  add_library(cardan_integrate_avx2 OBJECT lane_steppers_avx2.cpp)
  target_include_directories(cardan_integrate_avx2 PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(cardan_integrate_avx2 PRIVATE Eigen3::Eigen Boost::headers cardan_scene cardan_options)
  target_compile_options(cardan_integrate_avx2 PRIVATE ${CARDAN_AVX2_OPTIONS})
  target_sources(cardan_integrate PRIVATE $<TARGET_OBJECTS:cardan_integrate_avx2>)
  target_compile_definitions(cardan_integrate PRIVATE CARDAN_HAVE_AVX2_LANES)
endif()
