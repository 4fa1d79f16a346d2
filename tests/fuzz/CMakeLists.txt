# libFuzzer targets (clang only): built with FLATFLIGHT_BUILD_FUZZERS=ON, which also puts
# AddressSanitizer and UndefinedBehaviorSanitizer on every target (set in the top level).
add_executable(config_fuzzer config_fuzzer.cpp)
target_link_libraries(config_fuzzer PRIVATE flatflight_io)
target_compile_options(config_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(config_fuzzer PRIVATE -fsanitize=fuzzer)
flatflight_warnings(config_fuzzer)

# A bounded run in the test suite; scripts/fuzz.sh runs longer.
set(FLATFLIGHT_FUZZ_SECONDS 30 CACHE STRING "seconds per fuzzer in the test suite")
# New inputs go to the build tree's corpus (the first directory); the committed seeds are read.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/config_corpus)
add_test(NAME config_fuzzer
  COMMAND config_fuzzer -max_total_time=${FLATFLIGHT_FUZZ_SECONDS} -rss_limit_mb=2048
          -max_len=4096 -timeout=10 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/
          ${CMAKE_CURRENT_BINARY_DIR}/config_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

add_executable(mavlink_fuzzer mavlink_fuzzer.cpp)
target_link_libraries(mavlink_fuzzer PRIVATE flatflight_bridge)
target_compile_options(mavlink_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(mavlink_fuzzer PRIVATE -fsanitize=fuzzer)
flatflight_warnings(mavlink_fuzzer)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mavlink_corpus)
add_test(NAME mavlink_fuzzer
  COMMAND mavlink_fuzzer -max_total_time=${FLATFLIGHT_FUZZ_SECONDS} -rss_limit_mb=2048
          -max_len=2048 -timeout=10 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/mavlink-
          ${CMAKE_CURRENT_BINARY_DIR}/mavlink_corpus)

# The path files (waypoint CSV and YAML, samples CSV), campaign specs and the simulated
# autopilot's command handling; committed seeds in corpus_path and corpus_campaign, none for
# the sitl (its operations are built from any bytes).
foreach(target path campaign sitl)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_compile_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  flatflight_warnings(${target}_fuzzer)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${target}_corpus)
  set(seeds "")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus_${target})
    set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus_${target})
  endif()
  add_test(NAME ${target}_fuzzer
    COMMAND ${target}_fuzzer -max_total_time=${FLATFLIGHT_FUZZ_SECONDS} -rss_limit_mb=2048
            -max_len=4096 -timeout=10 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${target}-
            ${CMAKE_CURRENT_BINARY_DIR}/${target}_corpus ${seeds})
endforeach()
target_link_libraries(path_fuzzer PRIVATE flatflight_io)
target_link_libraries(campaign_fuzzer PRIVATE flatflight_campaign)
target_link_libraries(sitl_fuzzer PRIVATE flatflight_sitl flatflight_io)
