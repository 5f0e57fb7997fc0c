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
# The planner's dense algebra (Eigen) runs about twice as fast with the build machine's vector units. Builds are
# made where they run (the scripts and CI build from source), so this is on by default; turn it off to build a
# binary for another x86-64 machine. Never -ffast-math: the derivative tests pin exact arithmetic.
option(HMPC_NATIVE_ARCH "Compile for the build machine's processor (-march=native)" ON)
if(HMPC_NATIVE_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native HMPC_HAS_MARCH_NATIVE)
  if(HMPC_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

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
