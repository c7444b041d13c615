synergos_test(NAME common_test SOURCES common_test.cc DEPS synergos::common)
