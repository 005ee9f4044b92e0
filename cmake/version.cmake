# Writes OUTPUT from INPUT with CARDAN_VERSION = VERSION and CARDAN_GIT_DESCRIBE = the output of
# `GIT describe --always --dirty` in SOURCE_DIR ("" when GIT is empty or the tree is no checkout).
# configure_file leaves OUTPUT untouched when the text is the same, so nothing recompiles.
#   cmake -DINPUT=... -DOUTPUT=... -DVERSION=0.1.0 -DSOURCE_DIR=... -DGIT=/usr/bin/git -P version.cmake
set(CARDAN_VERSION "${VERSION}")
set(CARDAN_GIT_DESCRIBE "")
if(GIT)
  execute_process(COMMAND "${GIT}" describe --always --dirty
                  WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE status ERROR_QUIET)
  if(status EQUAL 0)
    set(CARDAN_GIT_DESCRIBE "${describe}")
  endif()
endif()
configure_file("${INPUT}" "${OUTPUT}" @ONLY)
