cmake_minimum_required(VERSION 3.18)
project(hmpc VERSION 0.1.0 LANGUAGES CXX)

# hmpc: real-time whole-body MPC for humanoids. Every dependency comes from Debian bookworm's packages
# (scripts/install-deps.sh); nothing is downloaded at build time.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Debian's mujocoConfig.cmake names /usr/include/libqhull_r, which only libqhull-dev provides; MuJoCo's own
# headers do not need it, so the library is found directly instead of through that config.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(mujoco::mujoco UNKNOWN IMPORTED)
set_target_properties(mujoco::mujoco PROPERTIES
  IMPORTED_LOCATION ${MUJOCO_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${MUJOCO_INCLUDE_DIR})
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra)

# The runtime core: models, costs, planner, policy, agent, closed loop, and the hand-written tasks.
file(GLOB_RECURSE HMPC_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/runtime/*.cc)
list(FILTER HMPC_RUNTIME_SOURCES EXCLUDE REGEX "/runtime/cli/")
add_library(hmpc_runtime STATIC ${HMPC_RUNTIME_SOURCES})
target_include_directories(hmpc_runtime PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(hmpc_runtime PUBLIC mujoco::mujoco Eigen3::Eigen Threads::Threads)
target_compile_definitions(hmpc_runtime PUBLIC
  HMPC_DEFAULT_MODEL_PATH="/usr/share/mujoco/model")

# The command-line program: one binary with subcommands, like git.
file(GLOB HMPC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/runtime/cli/*.cc)
add_executable(hmpc ${HMPC_CLI_SOURCES})
target_link_libraries(hmpc PRIVATE hmpc_runtime)

option(HMPC_BUILD_TESTS "Build the Catch2 test suite" ON)
if(HMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
