cmake_minimum_required(VERSION 3.22)
project(synergos VERSION 0.1.0 LANGUAGES CXX)

# ---- options ---------------------------------------------------------------
option(SYNERGOS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SYNERGOS_BUILD_BENCH "Build synergos-bench" ON)
option(SYNERGOS_TSAN "Build with ThreadSanitizer (use a separate build folder)" OFF)
option(SYNERGOS_ASAN "Build with AddressSanitizer and UBSan (use a separate build folder)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(SYNERGOS_TSAN)
  add_compile_options(-fsanitize=thread -g -O1)
  add_link_options(-fsanitize=thread)
endif()
if(SYNERGOS_ASAN)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the shipped robot descriptions live; compiled into the binaries as the default, overridable
# at run time with SYNERGOS_ROBOTS_DIR or a command-line flag.
set(SYNERGOS_ROBOTS_DIR "${PROJECT_SOURCE_DIR}/robots" CACHE PATH "Robot descriptions folder")

# ---- dependencies (all Debian 12 packages) --------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(ompl REQUIRED)
find_package(spdlog REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(assimp REQUIRED)
find_package(Protobuf REQUIRED)
find_package(Threads REQUIRED)

include(cmake/SynergosHelpers.cmake)

add_subdirectory(proto)
add_subdirectory(core)
add_subdirectory(tools)
add_subdirectory(server)
add_subdirectory(clients)

if(SYNERGOS_BUILD_TESTS OR SYNERGOS_BUILD_BENCH)
  enable_testing()
  add_subdirectory(tests)
endif()
