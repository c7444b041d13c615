# The gRPC server (docs/server.md): thin adapters over core/ plus scheduler, registries and main.
find_package(nlohmann_json 3 REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(CLI11 QUIET CONFIG)

add_library(synergos_server STATIC
  status.cc
  scheduler.cc
  config.cc
  call.cc
  convert.cc
  scene_registry.cc
  model_registry.cc
  robot_service.cc
  scene_service.cc
  synergies_service.cc
  evaluation_service.cc
  goals.cc
  chapter5_plans.cc
  task_objects.cc
  model_selection.cc
  planning_service.cc
  recordings.cc
  mapping_service.cc
  execution_streams.cc
  execution_engine.cc
  execution_service.cc
  server.cc)
add_library(synergos::server ALIAS synergos_server)
target_include_directories(synergos_server PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_definitions(synergos_server PRIVATE SYNERGOS_VERSION="${PROJECT_VERSION}")
target_link_libraries(synergos_server
  PUBLIC synergos::proto_api synergos::robot synergos::scene synergos::collision synergos::synergy
         synergos::synergy_storage synergos::common gRPC::grpc++ gRPC::grpc++_reflection
  PRIVATE synergos::ik synergos::planning synergos::tasks synergos::demo synergos::mapping synergos::learning
          synergos::execution synergos::trajectory
          nlohmann_json::nlohmann_json Threads::Threads)

add_executable(synergosd main.cc)
target_compile_definitions(synergosd PRIVATE SYNERGOS_DEFAULT_ROBOTS_DIR="${SYNERGOS_ROBOTS_DIR}")
target_link_libraries(synergosd PRIVATE synergos::server)
if(TARGET CLI11::CLI11)
  target_link_libraries(synergosd PRIVATE CLI11::CLI11)
endif()
