# synergos-collision-pairs: generates the collision-pair block of a robot's groups file.
add_executable(synergos-collision-pairs collision_pairs.cc)
target_link_libraries(synergos-collision-pairs PRIVATE synergos::collision synergos::robot synergos::scene)

# synergos-inspect: the current main job of deploy/run.sh.
add_executable(synergos-inspect synergos_inspect.cc)
target_link_libraries(synergos-inspect PRIVATE synergos::collision synergos::robot synergos::scene synergos::ik)
target_compile_definitions(synergos-inspect PRIVATE SYNERGOS_DEFAULT_ROBOTS_DIR="${SYNERGOS_ROBOTS_DIR}")

# synergos-learn: learns the default synergy models (docs/models.md).
add_executable(synergos-learn synergos_learn.cc)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(synergos-learn PRIVATE synergos::learning synergos::demo_generator synergos::synergy_storage
  synergos::tasks synergos::scene nlohmann_json::nlohmann_json)
target_compile_definitions(synergos-learn PRIVATE SYNERGOS_DEFAULT_ROBOTS_DIR="${SYNERGOS_ROBOTS_DIR}"
  SYNERGOS_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# synergos-recorded-task: fills the queries of a task from real recordings (docs/tasks.md).
add_executable(synergos-recorded-task recorded_task.cc)
target_link_libraries(synergos-recorded-task PRIVATE synergos::learning synergos::planning synergos::tasks
  synergos::scene nlohmann_json::nlohmann_json)
target_compile_definitions(synergos-recorded-task PRIVATE SYNERGOS_DEFAULT_ROBOTS_DIR="${SYNERGOS_ROBOTS_DIR}"
  SYNERGOS_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
