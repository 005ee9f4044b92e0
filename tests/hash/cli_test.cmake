# `cardan hash` end to end. Run by ctest: cmake -DCARDAN=... -DSOURCE_DIR=... -DWORK_DIR=... -P this
set(fix ${SOURCE_DIR}/tests/hash/fixtures)
file(MAKE_DIRECTORY ${WORK_DIR})
file(WRITE ${WORK_DIR}/not_a_png.png "hello\n")
# The first 1000 bytes of a fixture (cmake cannot write binary itself).
execute_process(COMMAND head -c 1000 ${fix}/render_like_320x240.png OUTPUT_FILE ${WORK_DIR}/truncated.png)

function(expect what)
  if(NOT (${ARGN}))
    message(FATAL_ERROR "cardan hash: expected ${what}")
  endif()
endfunction()

# Good files: exit 0, one line each, values as in expected.tsv.
execute_process(COMMAND ${CARDAN} hash ${fix}/two_level_gray_64x64.png ${fix}/gray16_wide_60x40.png
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
expect("exit 0 for good files, got ${rc}: ${err}" rc EQUAL 0)
expect("the two-level ahash in: ${out}" out MATCHES "ahash 0f0f0f0f0f0f0f0f  dhash 5a5a5a5a5a5a5a5a  phash 9100000000000000  64x64 ")
expect("the 16-bit grey phash in: ${out}" out MATCHES "phash 8000ff0aff57ff00  60x40 ")

execute_process(COMMAND ${CARDAN} hash --json --bits 256 ${fix}/tiny_rgb_1x1.png
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
expect("exit 0 for --json" rc EQUAL 0)
expect("JSON fields in: ${out}" out MATCHES "\"width\": 1,[ \n]*\"height\": 1,[ \n]*\"sha256\": \"[0-9a-f]+\",[ \n]*\"ahash\": \"0+\"")

# Bad files: every file reported, the good one still printed, exit 1, each error names its file.
execute_process(COMMAND ${CARDAN} hash ${WORK_DIR}/not_a_png.png ${fix}/tiny_gray_7x3.png
                        ${WORK_DIR}/truncated.png ${WORK_DIR}/missing.png
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
expect("exit 1 when a file fails, got ${rc}" rc EQUAL 1)
expect("the good file hashed: ${out}" out MATCHES "tiny_gray_7x3.png")
expect("non-PNG named: ${err}" err MATCHES "not_a_png.png'?: not a PNG")
expect("truncated named: ${err}" err MATCHES "truncated.png'?: file is truncated")
expect("missing named: ${err}" err MATCHES "missing.png'?: cannot open")
expect("summary: ${err}" err MATCHES "3 of 4 files could not be hashed")

execute_process(COMMAND ${CARDAN} hash --bits 100 ${fix}/tiny_gray_7x3.png RESULT_VARIABLE rc
                OUTPUT_QUIET ERROR_QUIET)
expect("a non-zero exit for --bits 100" NOT rc EQUAL 0)
