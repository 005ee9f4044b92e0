# One folder per stage, one library per folder (scene -> model -> integrate -> render/plot ->
# image, video), and the thin `cardan` executable in app/. Each folder's CMakeLists lists its sources.
foreach(stage io text scene model integrate runs image video hash gl render plot output app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
