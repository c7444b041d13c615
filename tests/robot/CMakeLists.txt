synergos_test(NAME robot_test SOURCES robot_model_test.cc DEPS synergos::robot synergos::ik)
