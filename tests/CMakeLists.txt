# One Catch2 executable per area, each registered with ctest test by test.
# GL tests are tagged [gl] so they can be picked out: ctest -L gl, or cardan_tests_gfx "[gl]".
# Cluster tests (Slurm, GNU parallel) are labelled cluster: ctest -L cluster.
add_library(cardan_test_main OBJECT test_main.cpp)
target_link_libraries(cardan_test_main PUBLIC Catch2::Catch2)
target_include_directories(cardan_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})  # work_dir.hpp
# Without GL (CARDAN_WITH_GL=OFF) the drawing areas are left out.
set(CARDAN_DRAWING_TESTS gfx golden plot scan)
foreach(area sim chaos basins gfx hash golden plot scan scene rk video cluster fuzz)
  if(NOT CARDAN_WITH_GL AND area IN_LIST CARDAN_DRAWING_TESTS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
