# synergos-bench: each area adds its suite source here (bench_<area>.cc registers itself).
add_executable(synergos-bench
  bench_main.cc
  bench_ik.cc
  bench_synergy_math.cc
  bench_synergy_tree.cc
)
target_include_directories(synergos-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(synergos-bench PRIVATE synergos::common synergos::ik synergos::synergy)
