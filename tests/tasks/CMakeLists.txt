synergos_test(NAME tasks_test SOURCES tasks_test.cc DEPS synergos::tasks)
