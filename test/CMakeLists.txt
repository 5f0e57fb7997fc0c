find_package(Catch2 2.13 REQUIRED)
include(Catch)

file(GLOB HMPC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cc)
add_executable(hmpc_tests ${HMPC_TEST_SOURCES})
target_link_libraries(hmpc_tests PRIVATE hmpc_cli Catch2::Catch2)
target_include_directories(hmpc_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(hmpc_tests PRIVATE HMPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# One ctest entry per Catch2 test case, so `ctest` reports each by name. An entry that runs no test fails
# (`--warn NoTests`): a test name CMake splits (a ';' in it) would otherwise pass in CI without running.
catch_discover_tests(hmpc_tests EXTRA_ARGS --warn NoTests)

# The JSON Schema of the behavior format agrees with the loader (python3-jsonschema, python3-yaml).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME "behavior JSON Schema accepts the project's behaviors and rejects malformed specs"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_schema.py ${CMAKE_SOURCE_DIR})

# hmpc check, explain, compile and run --behaviors end to end: their output and exit status.
add_test(NAME "hmpc check, explain and compile report and exit as documented"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/behavior_commands.sh $<TARGET_FILE:hmpc> ${CMAKE_SOURCE_DIR})

# The LCM system as separate processes, each test in a network namespace of its own holding only lo
# (scripts/netns-run.sh), so multicast never leaves the machine.
add_executable(hmpc_lcm_inject ${CMAKE_CURRENT_SOURCE_DIR}/system/lcm_inject.cc)
target_link_libraries(hmpc_lcm_inject PRIVATE hmpc_runtime)
target_include_directories(hmpc_lcm_inject PRIVATE ${CMAKE_SOURCE_DIR})
# Lockstep (the robot waits for the controller's answer and for a plan at most 20 ms old), so the outcome does not
# depend on the load of the machine.
add_test(NAME "LCM system: sim, plan and control as separate processes keep the humanoid standing 10 s"
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh $<TARGET_FILE:hmpc> up --seconds 10 --lockstep)
add_test(NAME "LCM system faults: malformed and NaN messages, unknown commands, a delayed policy, the planner killed and restarted"
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/faults.sh
                 $<TARGET_FILE:hmpc> $<TARGET_FILE:hmpc_lcm_inject>)
add_test(NAME "LCM system: the operator console's commands are acknowledged or refused with the reason"
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/operator.sh $<TARGET_FILE:hmpc>)
add_test(NAME "LCM monitor: logs field for field, undecodable counted, live channels, exit statuses"
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/spy.sh
                 $<TARGET_FILE:hmpc> $<TARGET_FILE:hmpc_lcm_inject>)
add_test(NAME "LCM system: hmpc up --log records every channel and hmpc replay reproduces the logged policies"
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/replay.sh $<TARGET_FILE:hmpc>)
# The same system as threads on one memq:// instance: no network at all.
add_test(NAME "LCM system in one process over memq://: sim, plan and control keep the humanoid standing 10 s"
         COMMAND $<TARGET_FILE:hmpc> up --in-process --seconds 10 --lockstep)
