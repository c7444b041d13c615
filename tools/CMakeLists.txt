# synergos-collision-pairs: generates the collision-pair block of a robot's groups file.
add_executable(synergos-collision-pairs collision_pairs.cc)
target_link_libraries(synergos-collision-pairs PRIVATE synergos::collision synergos::robot synergos::scene)

# synergos-inspect: the current main job of deploy/run.sh.
add_executable(synergos-inspect synergos_inspect.cc)
target_link_libraries(synergos-inspect PRIVATE synergos::collision synergos::robot synergos::scene synergos::ik)
target_compile_definitions(synergos-inspect PRIVATE SYNERGOS_DEFAULT_ROBOTS_DIR="${SYNERGOS_ROBOTS_DIR}")
