# The `synergos` command-line client (docs/cli.md). It speaks only the public API: the generated
# code of proto/ (synergos::proto_api) and the standard gRPC health protocol, never core/.
find_package(gRPC CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# grpc.health.v1, the standard health protocol the server enables (grpc/health/v1/health.proto).
add_library(synergos_cli_health STATIC grpc/health/v1/health.proto)
protobuf_generate(TARGET synergos_cli_health LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET synergos_cli_health LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(synergos_cli_health PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(synergos_cli_health PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_compile_options(synergos_cli_health PRIVATE -Wno-all -Wno-extra)

# YAML request files are read when libyaml (Debian: libyaml-dev) is installed; JSON always.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(SYNERGOS_CLI_YAML QUIET IMPORTED_TARGET yaml-0.1)
endif()

add_executable(synergos
  cli/main.cc
  cli/session.cc
  cli/output.cc
  cli/request_file.cc
  cli/values.cc
  cli/cmd_robot.cc
  cli/cmd_scene.cc
  cli/cmd_plan.cc
  cli/cmd_map.cc
  cli/cmd_synergies.cc
  cli/cmd_evaluate.cc
  cli/cmd_health.cc
  cli/cmd_execute.cc)
target_include_directories(synergos PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(synergos PRIVATE SYNERGOS_VERSION="${PROJECT_VERSION}")
target_link_libraries(synergos PRIVATE synergos::proto_api synergos_cli_health gRPC::grpc++
  CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
if(SYNERGOS_CLI_YAML_FOUND)
  target_compile_definitions(synergos PRIVATE SYNERGOS_CLI_HAVE_YAML=1)
  target_link_libraries(synergos PRIVATE PkgConfig::SYNERGOS_CLI_YAML)
endif()

# synergos-controller-sim: a simulated joint controller for the Execution service
# (docs/execution.md). Public API only, like the CLI.
add_executable(synergos-controller-sim controller-sim/main.cc)
target_link_libraries(synergos-controller-sim PRIVATE synergos::proto_api gRPC::grpc++ CLI11::CLI11 Threads::Threads)
