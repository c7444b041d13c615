# Execution logic that is not transport (docs/execution.md): the state machine of an execution, the
# stop profile, start-time coordination of several controllers, interpolation of timed trajectories
# and the heartbeat and deviation supervision.
synergos_library(NAME execution
  SOURCES
    execution_state.cc
    stop_profile.cc
    timed_trajectory.cc
    supervision.cc
    start_sync.cc
  PUBLIC_DEPS synergos::trajectory synergos::robot synergos::common Eigen3::Eigen)
