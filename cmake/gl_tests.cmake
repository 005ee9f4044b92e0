# cardan_discover_gl_tests(TARGET): registers TARGET's Catch tests tagged [gl] once per GL backend
# compiled in (CARDAN_GL_BACKENDS), with CARDAN_GL=<backend> in the environment and " (<backend>)"
# after the name, under the ctest label gl; so `ctest -L gl` runs them under every backend. Tests
# also tagged [backends] choose their backends themselves and are left to the caller.
function(cardan_discover_gl_tests target)
  foreach(backend IN LISTS CARDAN_GL_BACKENDS)
    # --name (Catch's run name) makes the arguments differ per backend: Catch.cmake names the files
    # it generates after the arguments, not the environment.
    catch_discover_tests(${target} TEST_SPEC "[gl]~[backends]" EXTRA_ARGS --name ${target}-${backend}
                         TEST_SUFFIX " (${backend})" PROPERTIES LABELS gl ENVIRONMENT CARDAN_GL=${backend})
  endforeach()
endfunction()
