find_package(nlohmann_json 3 REQUIRED)
synergos_library(NAME scene
  SOURCES geometry.cc scene.cc
  PUBLIC_DEPS synergos::common Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json assimp::assimp ${OCTOMAP_LIBRARIES})
target_include_directories(synergos_scene SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
