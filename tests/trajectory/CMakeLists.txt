synergos_test(NAME trajectory_test SOURCES trajectory_test.cc
  DEPS synergos::trajectory synergos::collision synergos::robot synergos::scene)
