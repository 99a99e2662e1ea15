# ctest -L cluster: a real single-node Slurm (tests/cluster/with_slurm.sh starts and
# stops it, as root; Debian's slurm-wlm and munge from scripts/setup). Each test runs
# against its own cluster on its own ports; RUN_SERIAL, so a test's figures are not
# another's load. Without root or the packages: a failure in CI (CI=true), else skipped.
foreach(t batch tune)
  add_test(NAME cluster.slurm_${t}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with_slurm.sh ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_${t}.sh
            ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(cluster.slurm_${t} PROPERTIES LABELS cluster TIMEOUT 170 RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77)
endforeach()
