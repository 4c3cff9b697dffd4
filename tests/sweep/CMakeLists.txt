omnisim_test(sweep_test SOURCES sweep_file_test.cpp merge_test.cpp slurm_parts_test.cpp DEPS sweep config runner)
omnisim_test(sweep_cli_test SOURCES sweep_cli_test.cpp DEPS test_support)
# A one-node Slurm on this machine (needs root and the Debian packages slurm-wlm and munge;
# skipped otherwise).
add_test(NAME SweepSlurm.TwentyJobsThroughSbatchMatchTheLocalEngine
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:omnisim> ${PROJECT_SOURCE_DIR})
set_tests_properties(SweepSlurm.TwentyJobsThroughSbatchMatchTheLocalEngine PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# GNU parallel with this machine as its ssh login (needs openssh-server; skipped otherwise).
add_test(NAME SweepParallel.OverSshToThisMachineMatchesTheLocalEngine
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parallel_ssh_test.sh $<TARGET_FILE:omnisim> ${PROJECT_SOURCE_DIR})
set_tests_properties(SweepParallel.OverSshToThisMachineMatchesTheLocalEngine PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# The plan's bytes against those the plan wrote before it loaded a sweep's world once.
add_test(NAME SweepPlan.TheJobsFilesAreTheSameBytesAsBeforeTheWorldCache
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plan_bytes_test.sh $<TARGET_FILE:omnisim> ${PROJECT_SOURCE_DIR})
