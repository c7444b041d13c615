# synergos-bench: each area adds its suite source here (bench_<area>.cc registers itself).
add_executable(synergos-bench
  bench_main.cc
  bench_collision.cc
  bench_ik.cc
  bench_mapping.cc
  bench_planning.cc
  bench_rpc.cc
  bench_hd.cc
  bench_fos.cc
  bench_synergy_tree.cc
  bench_synergy_math.cc
  bench_trajectory.cc
  bench_trajectory_stream.cc
  bench_thesis.cc
  bench_task_queries.cc
  likeness_fit.cc
  experiment_log.cc
  reference_queries.cc
  task_world.cc
)
target_include_directories(synergos-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(synergos-bench PRIVATE synergos::common synergos::ik synergos::synergy)
target_link_libraries(synergos-bench PRIVATE synergos::collision synergos::robot synergos::scene)
target_link_libraries(synergos-bench PRIVATE synergos::mapping)
target_link_libraries(synergos-bench PRIVATE synergos::planning)
target_link_libraries(synergos-bench PRIVATE synergos::trajectory)
# bench_thesis: task files, model files and the task-set sampling of the server (server/goals.h).
target_link_libraries(synergos-bench PRIVATE synergos::tasks synergos::synergy_storage synergos::server)
# bench_thesis Table 5.3: the grasp types' hand postures of the demonstration generator.
target_link_libraries(synergos-bench PRIVATE synergos::demo_generator)
# bench_hd drives OMPL directly (the planar arm of Fig 4.8).
target_include_directories(synergos-bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(synergos-bench PRIVATE ${OMPL_LIBRARIES})
# bench_rpc starts the real synergosd and calls it through the generated client.
find_package(gRPC CONFIG REQUIRED)
target_link_libraries(synergos-bench PRIVATE synergos::proto_api gRPC::grpc++)
target_compile_definitions(synergos-bench PRIVATE SYNERGOSD_PATH="$<TARGET_FILE:synergosd>"
  SYNERGOS_BENCH_ROBOTS_DIR="${SYNERGOS_ROBOTS_DIR}" SYNERGOS_BENCH_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
add_dependencies(synergos-bench synergosd)

# The thesis harness writes logs that OMPL's own ompl_benchmark_statistics reads (a few seconds).
if(SYNERGOS_BUILD_TESTS)
  add_test(NAME thesis_harness_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/thesis_smoke.sh $<TARGET_FILE:synergos-bench>
                   ${PROJECT_SOURCE_DIR}/robots ${CMAKE_CURRENT_BINARY_DIR}/thesis_smoke)
  set_tests_properties(thesis_harness_smoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS bench)
endif()

# The thesis task queries (Table 4.2): task files, their worlds and the own-synergy plan (seconds).
if(SYNERGOS_BUILD_TESTS)
  synergos_test(NAME task_queries_test SOURCES task_queries_test.cc task_world.cc reference_queries.cc
    DEPS synergos::tasks synergos::synergy_storage synergos::server synergos::planning synergos::scene
         synergos::collision Threads::Threads)
  target_include_directories(task_queries_test PRIVATE ${PROJECT_SOURCE_DIR})
endif()

# The arithmetic of Table 4.4 and Fig 4.5 (t̂ of Eq 4.3, the plane fit, the dense path samples).
if(SYNERGOS_BUILD_TESTS)
  synergos_test(NAME likeness_fit_test SOURCES likeness_fit_test.cc likeness_fit.cc DEPS synergos::common)
  target_include_directories(likeness_fit_test PRIVATE ${PROJECT_SOURCE_DIR})
endif()
