synergos_test(NAME scene_test SOURCES scene_test.cc DEPS synergos::scene ${OCTOMAP_LIBRARIES})
target_include_directories(scene_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
