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
