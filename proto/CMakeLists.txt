# Generated protobuf code, one target per API area; generated sources go to the build tree and are
# included as "synergos/v1/<file>.pb.h". core/ never includes these: only adapters (storage, server)
# link them.

# synergos::proto_model: the synergy model file payload (docs/model-format.md).
add_library(synergos_proto_model STATIC synergos/v1/model.proto)
add_library(synergos::proto_model ALIAS synergos_proto_model)
protobuf_generate(TARGET synergos_proto_model LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(synergos_proto_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(synergos_proto_model PUBLIC protobuf::libprotobuf)
set_target_properties(synergos_proto_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code is not ours to lint.
target_compile_options(synergos_proto_model PRIVATE -Wno-all -Wno-extra)

# synergos::proto_api: the public gRPC API (docs/api.md): messages and generated service code of
# every service. Imports model.proto, whose generated code comes from synergos::proto_model.
find_package(gRPC CONFIG REQUIRED)
set(SYNERGOS_API_PROTOS
  synergos/v1/common.proto
  synergos/v1/robot.proto
  synergos/v1/scene.proto
  synergos/v1/planning.proto
  synergos/v1/mapping.proto
  synergos/v1/synergies.proto
  synergos/v1/evaluation.proto
  synergos/v1/execution.proto)
add_library(synergos_proto_api STATIC ${SYNERGOS_API_PROTOS})
add_library(synergos::proto_api ALIAS synergos_proto_api)
protobuf_generate(TARGET synergos_proto_api LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET synergos_proto_api LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(synergos_proto_api PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(synergos_proto_api PUBLIC synergos::proto_model protobuf::libprotobuf
  gRPC::grpc++ gRPC::grpc++_reflection)
set_target_properties(synergos_proto_api PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(synergos_proto_api PRIVATE -Wno-all -Wno-extra)
