cmake_minimum_required(VERSION 3.20)
# The one version: the file VERSION (CMake, the package config, the program, the Python
# package and pyproject.toml all read it).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION" FLATFLIGHT_VERSION LIMIT_COUNT 1)
project(flatflight VERSION ${FLATFLIGHT_VERSION} LANGUAGES CXX)

option(FLATFLIGHT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FLATFLIGHT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FLATFLIGHT_BUILD_APP "Build the flatflight command-line program" ON)
option(FLATFLIGHT_BUILD_PYTHON "Build the pybind11 Python module" OFF)
option(FLATFLIGHT_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(FLATFLIGHT_UNITY_TESTS "Compile each test program's files as one (quicker from clean)" ON)
option(FLATFLIGHT_BUILD_FUZZERS "Build the libFuzzer targets (clang; implies FLATFLIGHT_SANITIZE)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# plotly.js for the report page (fly --report): npm's minified 2-D and 3-D bundle.
set(FLATFLIGHT_PLOTLY_BUNDLE
    ${CMAKE_CURRENT_SOURCE_DIR}/python/plotlyjs/node_modules/plotly.js-gl3d-dist-min/plotly-gl3d.min.js)

# Link-time optimisation lets the plant's small per-step functions inline across files.
include(CheckIPOSupported)
check_ipo_supported(RESULT FLATFLIGHT_IPO OUTPUT FLATFLIGHT_IPO_MSG LANGUAGES CXX)
if(FLATFLIGHT_IPO AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()

if(FLATFLIGHT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FLATFLIGHT_BUILD_FUZZERS needs clang (CXX=clang++)")
  endif()
  set(FLATFLIGHT_SANITIZE ON)
  # Coverage feedback from the libraries too, not only from the fuzzer's own file.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(FLATFLIGHT_SANITIZE)
  # Every report is an error: UBSan does not recover, so a test that triggers it fails.
  # Without UBSan's object-size check: ASan checks every load and store against the bounds of
  # its heap, stack or global object already, and the check cost a fifth of the build's time in
  # Eigen's solvers.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=object-size
                      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

function(flatflight_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  # Installed static libraries must link into projects built without LTO too.
  if(CMAKE_INTERPROCEDURAL_OPTIMIZATION)
    target_compile_options(${target} PRIVATE -ffat-lto-objects)
  endif()
endfunction()

# --- flatflight::core: pure math and control, no I/O -------------------------------------------
add_library(flatflight_core
  src/core/rotation.cpp
  src/core/trajectories.cpp
  src/core/vehicle_params.cpp
  src/core/rotor_limits.cpp
  src/core/flatness_map.cpp
  src/core/full_flatness_map.cpp
  src/core/cancellation.cpp
  src/core/command.cpp
  src/core/tilt_prioritized_attitude.cpp
  src/core/disturbance_observer.cpp
  src/core/latency_compensation.cpp
  src/core/control_model.cpp
  src/core/lqr.cpp
  src/core/tracking_controller.cpp
  src/core/position_controller.cpp
  src/core/pid_controller.cpp
  src/core/se3_controller.cpp
  src/core/controller_params.cpp
  src/core/controller_registry.cpp
  src/core/example_controller.cpp
  src/core/command_limits.cpp
  src/core/validation.cpp
  src/core/feasibility.cpp
  src/core/flight_log.cpp)
add_library(flatflight::core ALIAS flatflight_core)
set_target_properties(flatflight_core PROPERTIES EXPORT_NAME core OUTPUT_NAME flatflight_core)
target_compile_features(flatflight_core PUBLIC cxx_std_20)
target_include_directories(flatflight_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flatflight_core PUBLIC Eigen3::Eigen)
flatflight_warnings(flatflight_core)

# --- flatflight::planning: minimum-snap paths, time allocation, sampled trajectories ----------
add_library(flatflight_planning
  src/planning/min_snap_solver.cpp
  src/planning/along_path.cpp
  src/planning/min_snap_trajectory.cpp
  src/planning/time_allocation.cpp
  src/planning/waypoint_planner.cpp
  src/planning/state_join.cpp)
add_library(flatflight::planning ALIAS flatflight_planning)
set_target_properties(flatflight_planning PROPERTIES EXPORT_NAME planning
                                                     OUTPUT_NAME flatflight_planning)
# Debian's libnlopt-cxx-dev and libnlopt-dev both install an NLoptConfig.cmake; nlopt.hpp wraps
# the C library, so either target serves.
find_package(NLopt CONFIG REQUIRED)
if(TARGET NLopt::nlopt_cxx)
  set(FLATFLIGHT_NLOPT NLopt::nlopt_cxx)
else()
  set(FLATFLIGHT_NLOPT NLopt::nlopt)
endif()
target_link_libraries(flatflight_planning PUBLIC flatflight_core PRIVATE ${FLATFLIGHT_NLOPT})
flatflight_warnings(flatflight_planning)

# --- flatflight::sim: the plant (rigid body, rotors, attitude loop, environment) --------------
add_library(flatflight_sim
  src/sim/rigid_body.cpp
  src/sim/airframe.cpp
  src/sim/mixer.cpp
  src/sim/attitude_controller.cpp
  src/sim/environment.cpp
  src/sim/motion_capture.cpp
  src/sim/scenario.cpp
  src/sim/plant.cpp
  src/sim/simulator.cpp
  src/sim/lockstep_flights.cpp
  src/sim/vehicle_presets.cpp)
add_library(flatflight::sim ALIAS flatflight_sim)
set_target_properties(flatflight_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME flatflight_sim)
target_link_libraries(flatflight_sim PUBLIC flatflight_core)
flatflight_warnings(flatflight_sim)
# No fused multiply-add contraction (a no-op for the default x86-64 target, which has no FMA):
# the plant's scalar step and its lanes (sim/lockstep_flights.h) must stay the same arithmetic
# under any -march, so a flight flown beside another gives the bits it gives alone.
target_compile_options(flatflight_sim PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)

# --- flatflight::bridge: MAVLink messages, autopilot dialects, UDP and serial links ------------
add_library(flatflight_bridge src/bridge/mavlink_attitude_target.cpp src/bridge/mavlink_frame.cpp
  src/bridge/mavlink_messages.cpp src/bridge/frame_adapters.cpp src/bridge/thrust_model.cpp
  src/bridge/rotor_thrust_history.cpp
  src/bridge/link.cpp src/bridge/message_link.cpp src/bridge/udp_link.cpp src/bridge/serial_link.cpp src/bridge/autopilot_dialect.cpp)
add_library(flatflight::bridge ALIAS flatflight_bridge)
set_target_properties(flatflight_bridge PROPERTIES EXPORT_NAME bridge OUTPUT_NAME flatflight_bridge)
target_link_libraries(flatflight_bridge PUBLIC flatflight_core)
flatflight_warnings(flatflight_bridge)

# --- flatflight::mocap: motion capture (the VRPN tracker protocol, its client and server) ----
add_library(flatflight_mocap src/mocap/pose_filter.cpp src/mocap/vrpn_protocol.cpp src/mocap/vrpn_tracker_client.cpp
  src/mocap/vrpn_tracker_server.cpp)
add_library(flatflight::mocap ALIAS flatflight_mocap)
set_target_properties(flatflight_mocap PROPERTIES EXPORT_NAME mocap OUTPUT_NAME flatflight_mocap)
target_link_libraries(flatflight_mocap PUBLIC flatflight_core)
flatflight_warnings(flatflight_mocap)

# --- flatflight::offboard: the offboard program's logic (telemetry, mission, failsafes) -------
add_library(flatflight_offboard src/offboard/offboard_params.cpp src/offboard/mission.cpp
  src/offboard/telemetry.cpp src/offboard/offboard_client.cpp)
add_library(flatflight::offboard ALIAS flatflight_offboard)
set_target_properties(flatflight_offboard PROPERTIES EXPORT_NAME offboard
                                                     OUTPUT_NAME flatflight_offboard)
target_link_libraries(flatflight_offboard PUBLIC flatflight_bridge flatflight_mocap flatflight_planning)
flatflight_warnings(flatflight_offboard)

# --- flatflight::sitl: the simulator as a MAVLink vehicle with PX4's offboard semantics ------
add_library(flatflight_sitl src/sitl/simulated_autopilot.cpp)
add_library(flatflight::sitl ALIAS flatflight_sitl)
set_target_properties(flatflight_sitl PROPERTIES EXPORT_NAME sitl OUTPUT_NAME flatflight_sitl)
target_link_libraries(flatflight_sitl PUBLIC flatflight_bridge flatflight_mocap flatflight_sim)
flatflight_warnings(flatflight_sitl)

# --- flatflight::io: configuration and file formats -------------------------------------------
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
# Data compiled into flatflight_io: the vehicle presets and the flight suites, read with the
# configuration's own reader (io/vehicle_presets.h, io/benchmark_suite.h).
set(FLATFLIGHT_VEHICLE_FILES hexa_paper racer_5in crazyflie hummingbird px4_sih)
set(FLATFLIGHT_SUITE_FILES aggressive unknown)
function(flatflight_embed out dir)
  set(entries "")
  foreach(name ${ARGN})
    set(path "${CMAKE_CURRENT_SOURCE_DIR}/config/${dir}/${name}.yaml")
    file(READ "${path}" text)
    string(APPEND entries "    {\"${name}\", R\"flatflight_yaml(${text})flatflight_yaml\"},\n")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${path}")
  endforeach()
  set(${out} "${entries}" PARENT_SCOPE)
endfunction()
flatflight_embed(FLATFLIGHT_EMBEDDED_VEHICLES vehicles ${FLATFLIGHT_VEHICLE_FILES})
flatflight_embed(FLATFLIGHT_EMBEDDED_SUITES suites ${FLATFLIGHT_SUITE_FILES})
configure_file(cmake/embedded_files.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_files.cpp
               @ONLY)

add_library(flatflight_io
  ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_files.cpp
  src/io/yaml_reader.cpp
  src/io/config.cpp
  src/io/config_vehicle.cpp
  src/io/config_draws.cpp
  src/io/config_trajectory.cpp
  src/io/config_waypoints.cpp
  src/io/config_controller.cpp
  src/io/flight_length.cpp
  src/io/input_file.cpp
  src/io/csv_columns.cpp src/io/px4_topics.cpp
  src/io/output_file.cpp
  src/io/flight_report.cpp
  src/io/path_file.cpp
  src/io/benchmark_suite.cpp)
add_library(flatflight::io ALIAS flatflight_io)
set_target_properties(flatflight_io PROPERTIES EXPORT_NAME io OUTPUT_NAME flatflight_io)
target_link_libraries(flatflight_io PUBLIC flatflight_sim flatflight_planning flatflight_offboard
                                     nlohmann_json::nlohmann_json
                                     PRIVATE yaml-cpp fmt::fmt)
flatflight_warnings(flatflight_io)
target_include_directories(flatflight_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/io)

# --- flatflight::flight: a configuration made ready to fly (belief, planning, set-up) -------
add_library(flatflight_flight src/flight/belief.cpp src/flight/flight_config.cpp
  src/flight/flight_setup.cpp)
add_library(flatflight::flight ALIAS flatflight_flight)
set_target_properties(flatflight_flight PROPERTIES EXPORT_NAME flight OUTPUT_NAME flatflight_flight)
target_link_libraries(flatflight_flight PUBLIC flatflight_io)
flatflight_warnings(flatflight_flight)

# --- flatflight::identification: coefficients fitted from a flight log (on core) -------------
add_library(flatflight_identification src/identification/aerodynamics_fit.cpp)
add_library(flatflight::identification ALIAS flatflight_identification)
set_target_properties(flatflight_identification PROPERTIES EXPORT_NAME identification
                                                           OUTPUT_NAME flatflight_identification)
target_link_libraries(flatflight_identification PUBLIC flatflight_core PRIVATE fmt::fmt)
flatflight_warnings(flatflight_identification)

# --- flatflight::campaign: randomised flights in parallel (spec, counter RNG, runner, report) --
add_library(flatflight_campaign src/campaign/counter_rng.cpp src/campaign/campaign_spec.cpp
  src/campaign/batch_runner.cpp src/campaign/campaign_report.cpp)
add_library(flatflight::campaign ALIAS flatflight_campaign)
set_target_properties(flatflight_campaign PROPERTIES EXPORT_NAME campaign
                                                     OUTPUT_NAME flatflight_campaign)
find_package(Threads REQUIRED)
target_link_libraries(flatflight_campaign PUBLIC flatflight_flight PRIVATE yaml-cpp fmt::fmt
                                          Threads::Threads)
# io's internal headers (its YAML reader), which are not installed.
target_include_directories(flatflight_campaign PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
flatflight_warnings(flatflight_campaign)

if(FLATFLIGHT_BUILD_APP)
  find_package(CLI11 CONFIG REQUIRED)
  add_executable(flatflight app/main.cpp app/commands.cpp app/link_commands.cpp
                            app/campaign_command.cpp app/identify_command.cpp
                            app/subprocess.cpp)
  target_link_libraries(flatflight PRIVATE flatflight_flight flatflight_sitl flatflight_campaign
                                           flatflight_identification
                                           CLI11::CLI11 fmt::fmt)
  set(FLATFLIGHT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter with numpy")
  target_compile_definitions(flatflight PRIVATE
    FLATFLIGHT_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/python/flatflight_plot.py"
    FLATFLIGHT_PYTHON="${FLATFLIGHT_PYTHON}"
    FLATFLIGHT_BUILD_PYTHON_DIR="${CMAKE_BINARY_DIR}/python"
    FLATFLIGHT_VERSION="${PROJECT_VERSION}")
  flatflight_warnings(flatflight)
  install(TARGETS flatflight RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The plotting script and the figures modules it loads as a package, beside the program's data.
  install(PROGRAMS python/flatflight_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/flatflight)
  install(FILES python/flatflight/plot.py python/flatflight/plan_figures.py python/flatflight/course.py
                python/flatflight/report.py python/flatflight/animate.py
          DESTINATION ${CMAKE_INSTALL_DATADIR}/flatflight/flatflight)
  # The report page's plotly.js (npm, put in python/plotlyjs by scripts/install-deps.sh), beside
  # report.py; without it the page embeds python3-plotly's larger whole plotly.js.
  if(EXISTS ${FLATFLIGHT_PLOTLY_BUNDLE})
    install(FILES ${FLATFLIGHT_PLOTLY_BUNDLE} DESTINATION ${CMAKE_INSTALL_DATADIR}/flatflight/flatflight)
  endif()
endif()

if(FLATFLIGHT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FLATFLIGHT_BUILD_FUZZERS)
  # The numerical libraries keep their edge coverage but not libFuzzer's comparison tracing:
  # their integer comparisons are of loop indices and sizes, not of input bytes, and tracing
  # them was a quarter of the sitl fuzzer's time (in the physics).
  foreach(numeric flatflight_core flatflight_planning flatflight_sim)
    target_compile_options(${numeric} PRIVATE -fno-sanitize-coverage=trace-cmp)
  endforeach()
  add_subdirectory(tests/fuzz)
endif()

if(FLATFLIGHT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(FLATFLIGHT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# --- install and package config so that find_package(flatflight) works -------------------------
include(CMakePackageConfigHelpers)
install(TARGETS flatflight_core flatflight_planning flatflight_sim flatflight_bridge flatflight_mocap
  flatflight_offboard flatflight_sitl flatflight_io flatflight_flight flatflight_campaign
  flatflight_identification EXPORT flatflightTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flatflight DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT flatflightTargets NAMESPACE flatflight::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flatflight)
configure_package_config_file(cmake/flatflightConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flatflightConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flatflight)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flatflightConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flatflightConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/flatflightConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flatflight)
