synergos_test(NAME planning_test SOURCES planning_test.cc DEPS synergos::planning synergos::scene Threads::Threads)
