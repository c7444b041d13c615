synergos_test(NAME execution_test SOURCES execution_test.cc
  DEPS synergos::execution synergos::trajectory synergos::robot)
