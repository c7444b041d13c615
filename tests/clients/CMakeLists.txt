# Integration tests of the `synergos` CLI: the real synergosd on a loopback port (tests/server's
# ServerProcess) and the CLI binary run as a subprocess against it.
find_package(nlohmann_json 3 REQUIRED)

synergos_test(NAME cli_test
  SOURCES cli_test.cc
  DEPS synergos_test_health nlohmann_json::nlohmann_json
  LABELS integration)
target_include_directories(cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
target_compile_definitions(cli_test PRIVATE
  SYNERGOSD_PATH="$<TARGET_FILE:synergosd>"
  SYNERGOS_CLI_PATH="$<TARGET_FILE:synergos>"
  SYNERGOS_CLI_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/clients/examples")
add_dependencies(cli_test synergosd synergos)
