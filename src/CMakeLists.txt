# One folder per stage, one library per folder (scene -> model -> integrate -> render/plot ->
# image), and the thin `cardan` executable in app/. Each folder's CMakeLists lists its sources.
foreach(stage version scene model integrate io image hash gl render plot app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
