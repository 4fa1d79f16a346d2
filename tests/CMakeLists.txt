find_package(GTest REQUIRED)
include(GoogleTest)

# Linked without LTO (the libraries carry fat objects): an LTO link of every library into
# each of the test programs was half of the Release build's CPU time. INTERPROCEDURAL_OPTIMIZATION
# OFF alone is not enough: gcc's linker plugin still claims the fat objects' LTO sections (a
# 34 s link of campaign_tests, 0.3 s with -fno-lto). The shipped program, the module and the
# benchmarks keep LTO, and the CLI, end-to-end and Python tests run those.
function(flatflight_link_without_lto name)
  set_target_properties(${name} PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF)
  target_link_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-lto>)
endfunction()

# flatflight_test(NAME SOURCES... [LIBS LIBRARIES...]): LIBS before flatflight_flight, so that
# no static library is listed twice: the archives' index (gcc-ar, with the LTO plugin) names
# the fat objects' LTO symbols too, and a non-LTO link meeting an archive a second time loads
# its members again ("multiple definition").
function(flatflight_test name)
  cmake_parse_arguments(PARSE_ARGV 1 T "" "" "LIBS")
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  flatflight_link_without_lto(${name})
  # Each test program's files compiled as one (a unity build): they share gtest's and Eigen's
  # headers and most of their templates, which every file had compiled again (the sanitizer
  # build's test files: 488 s of CPU apart, 319 s as one file per program).
  if(FLATFLIGHT_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  # The test files themselves at -O1 in Release (after the build type's -O3: the last wins):
  # the code under test is the libraries', built as shipped; the tests' own Eigen and gtest
  # templates compile faster.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  target_link_libraries(${name} PRIVATE ${T_LIBS} flatflight_flight GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  flatflight_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

flatflight_test(core_tests
  core/rotation_test.cpp
  core/trajectories_test.cpp
  core/flatness_map_test.cpp
  core/full_flatness_map_test.cpp
  core/tilt_prioritized_attitude_test.cpp
  core/command_limits_test.cpp
  core/latency_compensation_test.cpp
  core/disturbance_observer_test.cpp
  core/lqr_test.cpp
  core/feasibility_test.cpp
  core/validation_test.cpp
  core/pid_controller_test.cpp
  core/example_controller_test.cpp)
flatflight_test(planning_tests
  planning/min_snap_solver_test.cpp
  planning/along_path_test.cpp
  planning/time_allocation_test.cpp
  planning/waypoint_planner_test.cpp
  planning/min_snap_trajectory_test.cpp
  planning/state_join_test.cpp
  planning/exact_check_test.cpp)
# Counts heap allocations by replacing operator new: kept in its own binary.
flatflight_test(core_allocation_tests core/tracking_controller_test.cpp)
flatflight_test(sim_tests
  sim/rigid_body_test.cpp
  sim/mixer_test.cpp
  sim/attitude_controller_test.cpp
  sim/environment_test.cpp
  sim/closed_loop_test.cpp
  sim/lockstep_flights_test.cpp
  sim/disturbance_flight_test.cpp
  sim/vehicle_presets_test.cpp)
target_compile_definitions(sim_tests PRIVATE FLATFLIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
flatflight_test(io_tests io/config_test.cpp io/config_golden_test.cpp io/config_keys_test.cpp
  io/flight_report_test.cpp
  io/path_file_test.cpp io/benchmark_suite_test.cpp)
target_compile_definitions(io_tests PRIVATE FLATFLIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(io_tests PRIVATE yaml-cpp)
flatflight_test(bridge_tests bridge/mavlink_attitude_target_test.cpp bridge/mavlink_frame_test.cpp
  bridge/frame_adapters_test.cpp bridge/thrust_model_test.cpp bridge/rotor_thrust_history_test.cpp
  bridge/udp_link_test.cpp
  bridge/autopilot_dialect_test.cpp bridge/serial_link_test.cpp)  # flatflight_flight has bridge
# flatflight_flight has mocap (through offboard): listed again, its LTO objects were linked twice.
flatflight_test(mocap_tests mocap/pose_filter_test.cpp mocap/vrpn_protocol_test.cpp
  mocap/vrpn_tracker_test.cpp)
flatflight_test(offboard_tests offboard/offboard_client_test.cpp sitl/simulated_autopilot_test.cpp
  sitl/simulated_autopilot_ardupilot_test.cpp
  LIBS flatflight_sitl)  # flatflight_flight has offboard
target_compile_definitions(offboard_tests PRIVATE FLATFLIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
flatflight_test(flight_tests flight/belief_test.cpp flight/race_course_test.cpp
  flight/px4_sih_test.cpp)
target_compile_definitions(flight_tests PRIVATE FLATFLIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
flatflight_test(campaign_tests campaign/campaign_test.cpp LIBS flatflight_campaign)
target_compile_definitions(campaign_tests PRIVATE FLATFLIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Cross-check against an independent MAVLink implementation (npm node-mavlink, installed by
# scripts/install-deps.sh into tests/bridge/peer/node_modules).
add_executable(mavlink_peer_tool bridge/mavlink_peer_tool.cpp)
target_link_libraries(mavlink_peer_tool PRIVATE flatflight_bridge)
flatflight_link_without_lto(mavlink_peer_tool)
flatflight_warnings(mavlink_peer_tool)
find_program(FLATFLIGHT_NODE node)
if(FLATFLIGHT_NODE)
  add_test(NAME mavlink_peer_node_mavlink
    COMMAND ${FLATFLIGHT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/bridge/peer/check_peer.mjs
            $<TARGET_FILE:mavlink_peer_tool>
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/bridge/peer)
endif()

if(FLATFLIGHT_BUILD_APP)
  add_test(NAME cli_tests COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh
                                  $<TARGET_FILE:flatflight>)
  # `flatflight sitl` and `flatflight offboard` as two processes over loopback UDP.
  foreach(case nominal drop diverted race offboard_killed telemetry_stopped mocap ardupilot)
    add_test(NAME offboard_e2e_${case}
      COMMAND ${FLATFLIGHT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/offboard/offboard_e2e_test.py
              $<TARGET_FILE:flatflight> ${case})
    set_tests_properties(offboard_e2e_${case} PROPERTIES TIMEOUT 180 LABELS e2e)
  endforeach()
  # The race flies 12 m/s in real time (1 ms late is 12 mm) and the motion-capture flight
  # checks the age of each state to a millisecond: both run alone. Beside other tests and a
  # background fuzzer the race flew 0.0134 m rms against its 0.0092 m bound (0.0051 m alone),
  # and the motion-capture flight's mean state age came out -1.9 and -1.8 ms (the sitl, behind
  # its schedule, answered TIMESYNC with its stalled clock; it answers with the steady one now).
  set_tests_properties(offboard_e2e_race offboard_e2e_mocap PROPERTIES RUN_SERIAL TRUE)
  # The sitl's VRPN server read by a decoder written from VRPN's protocol, not flatflight's.
  add_test(NAME vrpn_independent_decoder
    COMMAND ${FLATFLIGHT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mocap/vrpn_decode_test.py
            $<TARGET_FILE:flatflight>)
  set_tests_properties(vrpn_independent_decoder PROPERTIES TIMEOUT 60)
endif()

add_test(NAME install_and_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
flatflight_test(identification_tests identification/aerodynamics_fit_test.cpp
  LIBS flatflight_identification)
