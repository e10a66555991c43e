# Killed jobs and full disks (docs/RELIABILITY.md). CI runs a few trials; scripts/reliability.sh
# runs the full budgets.
add_test(NAME kill_trials
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/kill_trials.py
                 --tessera $<TARGET_FILE:tessera> --source ${CMAKE_SOURCE_DIR}
                 --work ${CMAKE_BINARY_DIR}/test_data/kill_trials --trials 3 --seed 1)
set_tests_properties(kill_trials PROPERTIES LABELS "app;reliability" TIMEOUT 900)

add_test(NAME full_disk_and_read_only_project
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/full_disk.py
                 --tessera $<TARGET_FILE:tessera> --source ${CMAKE_SOURCE_DIR}
                 --work ${CMAKE_BINARY_DIR}/test_data/full_disk)
set_tests_properties(full_disk_and_read_only_project PROPERTIES LABELS "app;reliability"
                     TIMEOUT 900 SKIP_RETURN_CODE 77)
