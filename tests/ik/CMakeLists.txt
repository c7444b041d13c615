synergos_test(NAME ik_test SOURCES ur5_ik_test.cc DEPS synergos::ik)
