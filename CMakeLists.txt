cmake_minimum_required(VERSION 3.19)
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
find_package(yaml-cpp REQUIRED)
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

# The runtime core: models, costs, planner, policy, agent, closed loop.
file(GLOB_RECURSE HMPC_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/runtime/*.cc)
list(FILTER HMPC_RUNTIME_SOURCES EXCLUDE REGEX "/runtime/cli/")
add_library(hmpc_runtime STATIC ${HMPC_RUNTIME_SOURCES})
target_include_directories(hmpc_runtime PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(hmpc_runtime PUBLIC mujoco::mujoco Eigen3::Eigen Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(hmpc_runtime PUBLIC
  HMPC_DEFAULT_MODEL_PATH="/usr/share/mujoco/model")

# The behavior compiler: YAML specs checked against the MJCF model and turned into C++ (compiler/README.md).
# hmpcc is its build-time front end; users reach the same code through `hmpc check|explain|compile`.
file(GLOB HMPC_COMPILER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/compiler/*.cc)
list(FILTER HMPC_COMPILER_SOURCES EXCLUDE REGEX "/compiler/hmpcc_main.cc$")
add_library(hmpc_compiler STATIC ${HMPC_COMPILER_SOURCES})
target_link_libraries(hmpc_compiler PUBLIC hmpc_runtime yaml-cpp)
# Where `hmpc compile` finds the headers generated code includes (overridable with HMPC_INCLUDE_DIR).
target_compile_definitions(hmpc_compiler PRIVATE
  HMPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HMPC_MUJOCO_INCLUDE_DIR="${MUJOCO_INCLUDE_DIR}")
add_executable(hmpcc ${CMAKE_SOURCE_DIR}/compiler/hmpcc_main.cc)
target_link_libraries(hmpcc PRIVATE hmpc_compiler)

# The behaviors: every behaviors/*.yaml compiled to C++ in the build tree at build time, keyed by content hash
# (the generated file changes only when the spec, the model or the compiler does), and linked into hmpc.
file(GLOB HMPC_BEHAVIOR_SPECS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/behaviors/*.yaml)
list(SORT HMPC_BEHAVIOR_SPECS)
set(HMPC_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated/behaviors)
file(MAKE_DIRECTORY ${HMPC_GENERATED_DIR})
set(HMPC_BEHAVIOR_SOURCES)
set(HMPC_BEHAVIOR_NAMES)
foreach(spec ${HMPC_BEHAVIOR_SPECS})
  get_filename_component(name ${spec} NAME_WE)
  file(RELATIVE_PATH relative_spec ${CMAKE_SOURCE_DIR} ${spec})
  set(generated ${HMPC_GENERATED_DIR}/${name}.cc)
  # Run from the source root so that messages and the generated code name the spec as behaviors/NAME.yaml.
  add_custom_command(
    OUTPUT ${generated}
    COMMAND hmpcc generate ${relative_spec} ${generated} ${generated}.d
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    DEPENDS hmpcc ${spec}
    DEPFILE ${generated}.d
    COMMENT "Compiling behavior ${name}.yaml"
    VERBATIM)
  list(APPEND HMPC_BEHAVIOR_SOURCES ${generated})
  list(APPEND HMPC_BEHAVIOR_NAMES ${name})
endforeach()
set(HMPC_REGISTRY ${HMPC_GENERATED_DIR}/compiled_behaviors.cc)
add_custom_command(
  OUTPUT ${HMPC_REGISTRY}
  COMMAND hmpcc registry ${HMPC_REGISTRY} ${HMPC_BEHAVIOR_NAMES}
  DEPENDS hmpcc ${HMPC_BEHAVIOR_SPECS}
  COMMENT "Writing the registry of compiled behaviors"
  VERBATIM)
add_library(hmpc_behaviors STATIC ${HMPC_BEHAVIOR_SOURCES} ${HMPC_REGISTRY})
# Generated code is held to the strictest warnings, so that a spec cannot produce sloppy C++.
target_compile_options(hmpc_behaviors PRIVATE -Werror)
target_link_libraries(hmpc_behaviors PUBLIC hmpc_runtime)

# The command-line program: one binary with subcommands, like git.
file(GLOB HMPC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/runtime/cli/*.cc)
add_executable(hmpc ${HMPC_CLI_SOURCES})
target_link_libraries(hmpc PRIVATE hmpc_runtime hmpc_compiler hmpc_behaviors)

option(HMPC_BUILD_TESTS "Build the Catch2 test suite" ON)
if(HMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
