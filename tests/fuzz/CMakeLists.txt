# libFuzzer targets (clang with -DCARDAN_FUZZ=ON; run by .ci/hardening): the readers of files cardan
# writes and reads back. The PNG and scene targets are in tests/hash.
if(CARDAN_FUZZ)
  foreach(pair "merge;1" "library;2" "provenance;3")
    list(GET pair 0 name)
    list(GET pair 1 id)
    add_executable(cardan_fuzz_${name} fuzz_files.cpp)
    target_compile_definitions(cardan_fuzz_${name} PRIVATE CARDAN_FUZZ_TARGET=${id})
    target_link_libraries(cardan_fuzz_${name} PRIVATE cardan_output cardan_hash cardan_io cardan_scene cardan_options)
    target_compile_options(cardan_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=unreachable)
    target_link_options(cardan_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
