synergos_test(NAME planning_test SOURCES planning_test.cc DEPS synergos::planning synergos::scene Threads::Threads)
# HD-RRT* (Section 4.3): drives OMPL directly (planar arm), so it adds OMPL's headers and libraries.
synergos_test(NAME hd_rrtstar_test SOURCES hd_rrtstar_test.cc
  DEPS synergos::planning synergos::scene ${OMPL_LIBRARIES} Threads::Threads)
target_include_directories(hd_rrtstar_test SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# The first-order planners (VF-RRT, FOS-KPIECE, FOS-BKPIECE) drive OMPL directly.
synergos_test(NAME fos_planners_test SOURCES fos_planners_test.cc
  DEPS synergos::planning synergos::scene ${OMPL_LIBRARIES} Threads::Threads)
target_include_directories(fos_planners_test SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# Chapter 5 planners (approach, hand-arm multi-goal), the trees they share with ZOS-RRTConnect, and
# shortcutting; drive OMPL directly for the planners' EXTEND and parameters.
synergos_test(NAME chapter5_planners_test SOURCES chapter5_planners_test.cc bidirectional_trees_test.cc
  DEPS synergos::planning synergos::scene ${OMPL_LIBRARIES} Threads::Threads)
target_include_directories(chapter5_planners_test SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# The hand-arm planner on the bookshelf task of Section 5.2.4 with the real grasp models: task file,
# model files, the grasp postures of the demonstration generator and the hand mapping.
synergos_test(NAME hand_arm_bookshelf_test SOURCES hand_arm_bookshelf_test.cc
  DEPS synergos::planning synergos::scene synergos::tasks synergos::synergy_storage synergos::mapping
       synergos::demo_generator ${OMPL_LIBRARIES} Threads::Threads)
target_include_directories(hand_arm_bookshelf_test SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
