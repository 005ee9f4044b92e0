# Golden image tests: every scene rendered small and checked against tests/golden/<name>.hashes
# with `cardan check` (see golden.sh; re-bless with tests/golden/bless.sh BUILD_DIR).
if(TARGET cardan)
  execute_process(COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden.sh cardan list
                  OUTPUT_VARIABLE CARDAN_GOLDEN_NAMES OUTPUT_STRIP_TRAILING_WHITESPACE)
  separate_arguments(CARDAN_GOLDEN_NAMES)
  # Once per GL backend (CARDAN_GL in the environment of cardan): the same hashes pass under each.
  foreach(backend IN LISTS CARDAN_GL_BACKENDS)
    foreach(name IN LISTS CARDAN_GOLDEN_NAMES)
      add_test(NAME golden_${name}_${backend}
               COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden.sh $<TARGET_FILE:cardan> check ${name}
                       ${CMAKE_CURRENT_BINARY_DIR}/${backend}/${name})
      set_tests_properties(golden_${name}_${backend} PROPERTIES LABELS "golden;gl" TIMEOUT 120
                           ENVIRONMENT CARDAN_GL=${backend})
    endforeach()
  endforeach()
endif()

# The GL backend choice end to end: --version names the context; with EGL's driver out of reach
# (LIBGL_DRIVERS_PATH), egl fails naming each platform's failure and auto falls back to OSMesa.
if(TARGET cardan)
  add_test(NAME cardan_version COMMAND $<TARGET_FILE:cardan> --version)
  string(REPLACE ";" ", " backends "${CARDAN_GL_BACKENDS}")
  set_tests_properties(cardan_version PROPERTIES LABELS gl
    PASS_REGULAR_EXPRESSION "^cardan ${PROJECT_VERSION}[^\n]*\nGL backends compiled in: ${backends}\nGL context \\(asked for auto\\): (egl-surfaceless|egl-device|osmesa)\n  GL_VENDOR    [^\n]+\n  GL_RENDERER  llvmpipe")
  if(CARDAN_HAVE_EGL)
    add_test(NAME cardan_gl_egl_fails COMMAND $<TARGET_FILE:cardan> --gl egl --version)
    set_tests_properties(cardan_gl_egl_fails PROPERTIES LABELS gl ENVIRONMENT LIBGL_DRIVERS_PATH=/nonexistent
      PASS_REGULAR_EXPRESSION "cardan: error: no GL context \\(asked for egl\\): egl: surfaceless platform: eglInitialize failed \\(EGL_NOT_INITIALIZED\\); device platform: eglInitialize failed \\(EGL_NOT_INITIALIZED\\)")
  endif()
  if(CARDAN_HAVE_EGL AND CARDAN_HAVE_OSMESA)
    add_test(NAME cardan_gl_auto_falls_back COMMAND $<TARGET_FILE:cardan> --version)
    set_tests_properties(cardan_gl_auto_falls_back PROPERTIES LABELS gl
      ENVIRONMENT "LIBGL_DRIVERS_PATH=/nonexistent;CARDAN_GL=auto"
      PASS_REGULAR_EXPRESSION "GL context \\(asked for auto\\): osmesa\n")
  endif()
  add_test(NAME cardan_gl_bad_request COMMAND $<TARGET_FILE:cardan> --version)
  set_tests_properties(cardan_gl_bad_request PROPERTIES LABELS gl ENVIRONMENT CARDAN_GL=vulkan
    PASS_REGULAR_EXPRESSION "cardan: error: CARDAN_GL: unknown GL backend \"vulkan\" \\(expected auto, egl or osmesa\\)")
endif()

# The check and render commands end to end (check_pixels: --baseline-dir and --report across machines),
# --resume after an interruption, unwritable and full outputs.
if(TARGET cardan)
  foreach(t check_cli check_pixels resume full_disk)
    add_test(NAME cardan_${t}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.sh $<TARGET_FILE:cardan> ${CMAKE_CURRENT_BINARY_DIR}/${t})
    set_tests_properties(cardan_${t} PROPERTIES LABELS gl TIMEOUT 300)
  endforeach()
endif()
