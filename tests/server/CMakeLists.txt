# Integration tests of synergosd: the real binary on a loopback port, a C++ client (server_test)
# and a Python client (python_client_test.py, Debian's python3-grpcio).
find_package(gRPC CONFIG REQUIRED)

# The standard health protocol's messages and client code, for the test's readiness check.
add_library(synergos_test_health STATIC grpc/health/v1/health.proto)
protobuf_generate(TARGET synergos_test_health LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET synergos_test_health LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(synergos_test_health PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(synergos_test_health PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_compile_options(synergos_test_health PRIVATE -Wno-all -Wno-extra)

# One ctest for the whole executable (not one per gtest case): its cases share one synergosd
# (SetUpTestSuite), so the server starts once instead of once per case.
find_package(GTest REQUIRED)
add_executable(server_test server_test.cc)
target_link_libraries(server_test PRIVATE synergos::proto_api synergos_test_health synergos::robot
                                          synergos::synergy_storage GTest::gtest GTest::gtest_main)
target_compile_definitions(server_test PRIVATE
  SYNERGOSD_PATH="$<TARGET_FILE:synergosd>"
  SYNERGOS_TEST_ROBOTS_DIR="${SYNERGOS_ROBOTS_DIR}"
  SYNERGOS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(server_test synergosd)
add_test(NAME server_test COMMAND server_test)
set_tests_properties(server_test PROPERTIES LABELS integration TIMEOUT 300)

add_test(NAME server_python_client
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py
          --synergosd $<TARGET_FILE:synergosd>
          --proto-dir ${PROJECT_SOURCE_DIR}/proto)
set_tests_properties(server_python_client PROPERTIES LABELS integration TIMEOUT 180)

# The Execution service with real synergos-controller-sim processes (docs/execution.md).
find_package(nlohmann_json 3 REQUIRED)
add_executable(execution_integration_test execution_test.cc)
target_link_libraries(execution_integration_test PRIVATE synergos::proto_api synergos_test_health synergos::robot
                                                        nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(execution_integration_test PRIVATE
  SYNERGOSD_PATH="$<TARGET_FILE:synergosd>"
  SYNERGOS_CONTROLLER_SIM_PATH="$<TARGET_FILE:synergos-controller-sim>"
  SYNERGOS_CLI_PATH="$<TARGET_FILE:synergos>"
  SYNERGOS_TEST_ROBOTS_DIR="${SYNERGOS_ROBOTS_DIR}")
add_dependencies(execution_integration_test synergosd synergos-controller-sim synergos)
add_test(NAME execution_integration_test COMMAND execution_integration_test)
# Real-time supervision at 125 and 500 Hz with 250 ms reaction bounds: run alone, so that another
# suite of the same ctest run does not take the cores its simulators and the server tick on.
set_tests_properties(execution_integration_test PROPERTIES LABELS integration TIMEOUT 180 RUN_SERIAL TRUE)

# The model registry over a models directory shared by replicas (no server process).
synergos_test(NAME model_registry_test SOURCES model_registry_test.cc DEPS synergos::server)

# The objects a task plan carries (server/task_objects.h; no server process).
synergos_test(NAME task_objects_test SOURCES task_objects_test.cc DEPS synergos::server synergos::tasks)

# TLS, mutual TLS, the bearer token and the non-loopback rule, over a real socket; certificates made
# at test time with the openssl command (Debian package openssl, install-deps.sh test group).
add_executable(security_test security_test.cc)
target_link_libraries(security_test PRIVATE synergos::proto_api synergos_test_health GTest::gtest GTest::gtest_main)
target_compile_definitions(security_test PRIVATE
  SYNERGOSD_PATH="$<TARGET_FILE:synergosd>"
  SYNERGOS_CLI_PATH="$<TARGET_FILE:synergos>")
add_dependencies(security_test synergosd synergos)
add_test(NAME server_security COMMAND security_test)
set_tests_properties(server_security PROPERTIES LABELS integration TIMEOUT 180)

# The chapter 5 planners (approach, hand_arm) through the Plan API: two servers (bookshelf and table
# scenes) with the shipped models; the bookshelf grasps built as Table 5.3 builds them.
add_executable(chapter5_api_test chapter5_api_test.cc)
target_link_libraries(chapter5_api_test PRIVATE synergos::proto_api synergos_test_health synergos::robot
                                                synergos::planning synergos::scene synergos::tasks synergos::mapping
                                                synergos::demo_generator ${OMPL_LIBRARIES} GTest::gtest
                                                GTest::gtest_main)
target_include_directories(chapter5_api_test SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_compile_definitions(chapter5_api_test PRIVATE
  SYNERGOSD_PATH="$<TARGET_FILE:synergosd>"
  SYNERGOS_TEST_ROBOTS_DIR="${SYNERGOS_ROBOTS_DIR}")
add_dependencies(chapter5_api_test synergosd)
add_test(NAME chapter5_api_test COMMAND chapter5_api_test)
set_tests_properties(chapter5_api_test PROPERTIES LABELS integration TIMEOUT 180)
