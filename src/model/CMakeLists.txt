add_library(cardan_model
  model.cpp
  kinematics.cpp
  dynamics.cpp
  tangent.cpp
  closed_form.cpp
  energy.cpp
  lane_dynamics.cpp
  lanes_sse2.cpp
  numerical_error.cpp
)
target_include_directories(cardan_model PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_model PUBLIC Eigen3::Eigen cardan_scene PRIVATE cardan_options)
# equations_n's loops for 4 to 8 links (NL = 0) are too large for clang to unroll as their pragmas
# ask, on duals and lanes; it says so for every instantiation, at optimisation time, where a
# diagnostic pragma around the include does not reach. GCC unrolls them.
set(CARDAN_MODEL_CLANG_OPTIONS $<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>)
target_compile_options(cardan_model PRIVATE ${CARDAN_MODEL_CLANG_OPTIONS})
# The AVX2 lanes as an object library of their own, so tests can read its symbols.
if(CARDAN_AVX2_LANES)
  add_library(cardan_model_avx2 OBJECT lanes_avx2.cpp)
  target_include_directories(cardan_model_avx2 PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(cardan_model_avx2 PRIVATE Eigen3::Eigen cardan_scene cardan_options)
  target_compile_options(cardan_model_avx2 PRIVATE ${CARDAN_AVX2_OPTIONS} ${CARDAN_MODEL_CLANG_OPTIONS})
  target_sources(cardan_model PRIVATE $<TARGET_OBJECTS:cardan_model_avx2>)
  target_compile_definitions(cardan_model PRIVATE CARDAN_HAVE_AVX2_LANES)
endif()
