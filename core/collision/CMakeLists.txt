# FCL (with OctoMap) is a private dependency: the public headers never include it.
synergos_library(NAME collision
  SOURCES collision_world.cc collision_checker.cc self_filter.cc
  PUBLIC_DEPS synergos::robot synergos::scene synergos::common Eigen3::Eigen
  PRIVATE_DEPS fcl ${OCTOMAP_LIBRARIES})
target_include_directories(synergos_collision SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
