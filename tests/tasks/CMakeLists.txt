synergos_test(NAME tasks_test SOURCES tasks_test.cc DEPS synergos::tasks)

# The recorded LEGO task's queries come from the shared data (one recording mapped again, ~2 s).
add_test(NAME recorded_task_reproduced
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/recorded_task_check.sh $<TARGET_FILE:synergos-recorded-task>
                 ${PROJECT_SOURCE_DIR}/robots ${PROJECT_SOURCE_DIR}/../shared/data
                 ${CMAKE_CURRENT_BINARY_DIR}/recorded_task_check)
set_tests_properties(recorded_task_reproduced PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS unit)
