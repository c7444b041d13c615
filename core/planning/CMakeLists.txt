# OMPL is a private dependency: planner.h, query.h, group_checker.h, thread_pool.h and cancel.h
# include no OMPL or Boost header. ompl_bridge.h, bidirectional_trees.h and the planners' headers are
# OMPL-facing.
synergos_library(NAME planning
  SOURCES
    thread_pool.cc
    group_checker.cc
    query.cc
    ompl_bridge.cc
    bidirectional_trees.cc
    zos_rrtconnect.cc
    first_order.cc
    vf_rrt.cc
    fos_kpiece.cc
    potential_field.cc
    hd_rrtstar.cc
    approach_planner.cc
    hand_arm_planner.cc
    shortcut.cc
    planner.cc
  PUBLIC_DEPS synergos::collision synergos::synergy synergos::robot synergos::common Eigen3::Eigen
    Threads::Threads
  PRIVATE_DEPS synergos::ik ${OMPL_LIBRARIES})
target_include_directories(synergos_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
