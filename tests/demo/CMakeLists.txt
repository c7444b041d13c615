synergos_test(NAME demo_test SOURCES demo_test.cc DEPS synergos::demo)
