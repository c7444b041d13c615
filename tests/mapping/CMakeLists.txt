synergos_test(NAME mapping_test SOURCES mapping_test.cc DEPS synergos::mapping)
