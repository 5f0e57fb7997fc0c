find_package(Catch2 2.13 REQUIRED)
include(Catch)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# The tiers (ctest -L LABEL): unit (fast, no closed loop), compiler (the behavior and scenario compiler; with
# unit the fast tier, `ctest -L 'unit|compiler'`), closed_loop (the scenarios in lockstep, judged by physical
# outcome) and system (the program end to end: the command line, and the LCM processes, each in a
# network namespace holding only lo). Benchmarks are not tests: build/bin/hmpc_bench (BENCHMARKS.md).
# Every test has a timeout; the system tests run alone (RUN_SERIAL), since the LCM processes run on the wall
# clock and a test beside them takes their CPU.

# Shared by every test program: the Catch2 entry point, small models and libraries, the compiler fixtures, the
# hand-written standing cost, and the allocation counter (an object library, so that its operator new is linked
# into every program that counts).
file(GLOB HMPC_TEST_FIXTURES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/reference/*.cc)
add_library(hmpc_test_fixtures OBJECT ${HMPC_TEST_FIXTURES})
target_link_libraries(hmpc_test_fixtures PUBLIC hmpc_cli Catch2::Catch2)
target_include_directories(hmpc_test_fixtures PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(hmpc_test_fixtures PUBLIC HMPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# One Catch2 program per tier, one ctest entry per test case, so that `ctest` reports each by name. An entry
# that runs no test fails (`--warn NoTests`): a test name CMake splits (a ';' in it) would otherwise pass in CI
# without running.
# COST orders a first run (a fresh clone has no timings of earlier runs): the long closed-loop tests start first,
# so that two of them share the cores while the short ones fill the gaps.
function(hmpc_test_tier tier label timeout cost)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/*.cc)
  add_executable(hmpc_${tier}_tests ${sources})
  target_link_libraries(hmpc_${tier}_tests PRIVATE hmpc_test_fixtures)
  catch_discover_tests(hmpc_${tier}_tests EXTRA_ARGS --warn NoTests
                       PROPERTIES LABELS ${label} TIMEOUT ${timeout} COST ${cost})
endfunction()
hmpc_test_tier(unit unit 300 1)
hmpc_test_tier(compiler compiler 600 1)
hmpc_test_tier(closed_loop closed_loop 3000 100)

file(GLOB HMPC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
add_executable(hmpc_bench ${HMPC_BENCH_SOURCES})
target_link_libraries(hmpc_bench PRIVATE hmpc_test_fixtures)

# The JSON Schema of the behavior format agrees with the loader (python3-jsonschema, python3-yaml).
add_test(NAME "behavior JSON Schema and hmpc check: the project's behaviors valid, every fixture the same verdict"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compiler/check_schema.py ${CMAKE_SOURCE_DIR}
                 $<TARGET_FILE:hmpc>)
set_tests_properties("behavior JSON Schema and hmpc check: the project's behaviors valid, every fixture the same verdict"
                     PROPERTIES LABELS compiler TIMEOUT 120)

# The program end to end. hmpc check, explain, compile, run (scenario files included) and run --behaviors: their
# output and exit status.
set(HMPC_SYSTEM_TESTS)
add_test(NAME "hmpc check, explain, compile and run report and exit as documented"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/behavior_commands.sh $<TARGET_FILE:hmpc> ${CMAKE_SOURCE_DIR})
list(APPEND HMPC_SYSTEM_TESTS "hmpc check, explain, compile and run report and exit as documented")
add_test(NAME "hmpc run --video renders a lockstep run headless into a video ffprobe reads back"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/video.sh $<TARGET_FILE:hmpc>)
list(APPEND HMPC_SYSTEM_TESTS "hmpc run --video renders a lockstep run headless into a video ffprobe reads back")

# The LCM system as separate processes, each test in a network namespace of its own holding only lo
# (scripts/netns-run.sh), so multicast never leaves the machine.
add_executable(hmpc_lcm_inject ${CMAKE_CURRENT_SOURCE_DIR}/system/lcm_inject.cc)
target_link_libraries(hmpc_lcm_inject PRIVATE hmpc_runtime)
target_include_directories(hmpc_lcm_inject PRIVATE ${CMAKE_SOURCE_DIR})
function(hmpc_system_test name)
  add_test(NAME "${name}" COMMAND ${ARGN})
  set(HMPC_SYSTEM_TESTS ${HMPC_SYSTEM_TESTS} "${name}" PARENT_SCOPE)
endfunction()
# Lockstep (the robot waits for the controller's answer and for a plan at most 20 ms old), so the outcome does not
# depend on the load of the machine.
hmpc_system_test("LCM system: sim, plan and control as separate processes keep the humanoid standing 10 s"
                 ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh $<TARGET_FILE:hmpc> up --seconds 10 --lockstep)
hmpc_system_test("LCM system faults: malformed and NaN messages, unknown commands, a delayed policy, the planner killed and restarted"
                 ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/faults.sh
                 $<TARGET_FILE:hmpc> $<TARGET_FILE:hmpc_lcm_inject>)
hmpc_system_test("LCM system on the estimate: the robot's sensors, the estimator calibrated in the harness, bad sensor messages refused"
                 ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/estimate.sh
                 $<TARGET_FILE:hmpc> $<TARGET_FILE:hmpc_lcm_inject>)
hmpc_system_test("LCM system: the operator console's commands are acknowledged or refused with the reason"
                 ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/operator.sh $<TARGET_FILE:hmpc>)
hmpc_system_test("LCM monitor: logs field for field, undecodable counted, live channels, exit statuses"
                 ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/spy.sh
                 $<TARGET_FILE:hmpc> $<TARGET_FILE:hmpc_lcm_inject>)
hmpc_system_test("LCM system: hmpc up --log records every channel and hmpc replay reproduces the logged policies"
                 ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/replay.sh $<TARGET_FILE:hmpc>)
hmpc_system_test("plots: scripts/plot.py draws a trace, a run's report and an LCM log as PNG and SVG, and refuses malformed input"
                 ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/plot.sh $<TARGET_FILE:hmpc>)
hmpc_system_test("hmpc view under Xvfb (over LCM, on the estimate beside the truth, and in process with run --view) shows the robot and sends the operator's commands, which the planner acknowledges"
                 ${CMAKE_SOURCE_DIR}/scripts/netns-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/system/view.sh $<TARGET_FILE:hmpc>)
# The same system as threads on one memq:// instance: no network at all.
hmpc_system_test("LCM system in one process over memq://: sim, plan and control keep the humanoid standing 10 s"
                 $<TARGET_FILE:hmpc> up --in-process --seconds 10 --lockstep)
set_tests_properties(${HMPC_SYSTEM_TESTS} PROPERTIES LABELS system TIMEOUT 900 RUN_SERIAL TRUE)
