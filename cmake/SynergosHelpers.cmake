# synergos_library(NAME <name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines the static library synergos_<name> with alias synergos::<name>. Headers are included as
# "core/<folder>/<file>.h" from the repository root.
function(synergos_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(synergos_${ARG_NAME} STATIC ${ARG_SOURCES})
  add_library(synergos::${ARG_NAME} ALIAS synergos_${ARG_NAME})
  target_include_directories(synergos_${ARG_NAME} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(synergos_${ARG_NAME} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(synergos_${ARG_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# synergos_test(NAME <name> SOURCES ... DEPS ... [LABELS ...])
# One GoogleTest executable per area, registered with CTest test by test.
function(synergos_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${ARG_NAME} PRIVATE
    SYNERGOS_TEST_ROBOTS_DIR="${SYNERGOS_ROBOTS_DIR}"
    SYNERGOS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    SYNERGOS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()
