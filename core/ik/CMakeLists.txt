synergos_library(NAME ik SOURCES ur5.cc PUBLIC_DEPS synergos::common Eigen3::Eigen)
