# ctest label `experiments`: metrics on hand-made signals, scenario files, and
# the paper's experiments reproduced in simulation.
hrcscan_add_test(NAME test_run_metrics LABEL experiments SOURCES test_run_metrics.cpp LIBS hrcscan_experiments)
hrcscan_add_test(NAME test_scenario LABEL experiments SOURCES test_scenario.cpp LIBS hrcscan_experiments)
hrcscan_add_test(NAME test_run_conditions LABEL experiments SOURCES test_run_conditions.cpp LIBS hrcscan_experiments)
hrcscan_add_test(NAME test_paper_reproduction LABEL experiments SOURCES test_paper_reproduction.cpp
  LIBS hrcscan_experiments TIMEOUT 600)
hrcscan_add_test(NAME test_gain_tuning LABEL experiments SOURCES test_gain_tuning.cpp LIBS hrcscan_identification)
hrcscan_add_test(NAME test_batch LABEL experiments SOURCES test_batch.cpp LIBS hrcscan_experiments)
hrcscan_add_test(NAME test_run_output LABEL experiments SOURCES test_run_output.cpp LIBS hrcscan_experiments)
hrcscan_add_test(NAME test_tuned_gains LABEL experiments SOURCES test_tuned_gains.cpp LIBS hrcscan_experiments)
hrcscan_add_test(NAME test_run_executor LABEL experiments SOURCES test_run_executor.cpp LIBS hrcscan_experiments)
# Issue 23 item 6, also `ctest -L security`: the Slurm executor against a fake Slurm on
# PATH (fake_slurm/), one test per failure mode; the real Slurm is tests/cluster's.
hrcscan_add_test(NAME test_slurm_executor LABEL "experiments;security" SOURCES test_slurm_executor.cpp
  LIBS hrcscan_experiments)
