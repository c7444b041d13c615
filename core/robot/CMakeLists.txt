synergos_library(NAME robot
  SOURCES robot_model.cc kinematics.cc
  PUBLIC_DEPS synergos::common Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model tinyxml2::tinyxml2)
