find_package(nlohmann_json 3 REQUIRED)
synergos_library(NAME tasks
  SOURCES grasp_taxonomy.cc task_file.cc sampling.cc
  PUBLIC_DEPS synergos::common Eigen3::Eigen
  PRIVATE_DEPS synergos::scene nlohmann_json::nlohmann_json)
