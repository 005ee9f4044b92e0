# One folder per stage, one library per folder (scene -> model -> integrate -> render/plot ->
# image, video), and the thin `cardan` executable in app/. Each folder's CMakeLists lists its sources.
set(CARDAN_DRAWING_STAGES gl render plot)
foreach(stage io text scene model integrate chaos basins runs image video hash gl render plot output app)
  if(NOT CARDAN_WITH_GL AND stage IN_LIST CARDAN_DRAWING_STAGES)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
