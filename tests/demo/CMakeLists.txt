synergos_test(NAME demo_test SOURCES demo_test.cc DEPS synergos::demo)
synergos_test(NAME generator_test SOURCES generator_test.cc DEPS synergos::demo_generator)
