# Clusters: the scripts `cardan slurm` writes (run by hand, a stand-in sbatch), a real one-node
# Slurm cluster brought up by the test (root; skipped otherwise), and GNU parallel.
# All labelled `cluster` (ctest -L cluster); exit status 77 is a skip. The timeout is above the
# cluster test's own bounded waits, so its cleanup always runs (it stops the daemons).
if(TARGET cardan)
  foreach(t slurm_scripts slurm_cluster parallel)
    add_test(NAME cardan_${t}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.sh $<TARGET_FILE:cardan> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cardan_${t} PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
