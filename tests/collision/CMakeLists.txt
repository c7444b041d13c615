synergos_test(NAME collision_test SOURCES collision_test.cc
  DEPS synergos::collision synergos::robot Threads::Threads ${OCTOMAP_LIBRARIES})
target_include_directories(collision_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
