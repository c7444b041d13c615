# Time parameterisation, sampling and the validation gate (docs/trajectory.md).
synergos_library(NAME trajectory
  SOURCES
    path.cc
    time_optimal.cc
    double_s.cc
    trajectory.cc
    sampling.cc
    validate.cc
  PUBLIC_DEPS synergos::collision synergos::robot synergos::common Eigen3::Eigen)
