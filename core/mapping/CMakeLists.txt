# Human-to-robot mapping (thesis Section 3.1.4, Eq 3.9-3.11); NLopt stays private.
find_package(NLopt REQUIRED)
synergos_library(NAME mapping
  SOURCES human_frame.cc arm_points.cc minimise.cc hand_mapper.cc mapper.cc
  PUBLIC_DEPS synergos::robot synergos::ik synergos::collision synergos::common Eigen3::Eigen
  PRIVATE_DEPS NLopt::nlopt)
