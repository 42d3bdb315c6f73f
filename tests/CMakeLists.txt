include(GoogleTest)

# The forest of the tests that run the real tracker through the tools (late fusion):
# a fixture any of them pulls in, handed over in HANDLOOP_FOREST.
set(test_forest ${PROJECT_BINARY_DIR}/test_forest/test.forest)
add_test(NAME test_forest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/make_test_forest.sh
  $<TARGET_FILE:handloop> ${PROJECT_BINARY_DIR}/test_forest)
set_tests_properties(test_forest PROPERTIES FIXTURES_SETUP test_forest LABELS unit TIMEOUT 600)

# Registers a GoogleTest program's tests with the label `unit`: each test its own CTest
# test, or in a sanitizer build `shards` CTest tests of one process each (GoogleTest's
# own sharding: every test runs exactly once). Under ASan a process start and the
# meshes and rigs the tests share through function-local statics cost seconds, paid
# once a shard instead of once a test. NEEDS_FOREST: the test_forest fixture. COST:
# a shard's relative run time under the sanitizers, so ctest starts the longest first
# and the two cores finish together.
function(handloop_add_unit_tests target shards)
  cmake_parse_arguments(PARSE_ARGV 2 arg "NEEDS_FOREST" "COST" "")
  set(properties LABELS unit)
  set(environment "")
  if(arg_NEEDS_FOREST)
    list(APPEND properties FIXTURES_REQUIRED test_forest)
    set(environment "HANDLOOP_FOREST=${test_forest}")
  endif()
  if(NOT HANDLOOP_SANITIZE)
    if(arg_NEEDS_FOREST)
      list(APPEND properties ENVIRONMENT ${environment})
    endif()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
    return()
  endif()
  math(EXPR last "${shards} - 1")
  foreach(index RANGE ${last})
    set(name ${target}.shard_${index}_of_${shards})
    add_test(NAME ${name} COMMAND ${target})
    set_tests_properties(${name} PROPERTIES ${properties} TIMEOUT 1200 COST "${arg_COST}"
      ENVIRONMENT "GTEST_TOTAL_SHARDS=${shards};GTEST_SHARD_INDEX=${index};${environment}")
  endforeach()
endfunction()

# One test program per module; every test carries the CTest label `unit`.
file(GLOB sim_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/internal/*_test.cc)
list(APPEND sim_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/sim/test_hands.cc)
add_executable(sim_test ${sim_test_sources})
target_include_directories(sim_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sim_test PRIVATE handloop_sim GTest::gtest_main GTest::gmock
  opencv_imgproc opencv_imgcodecs assimp::assimp)
target_compile_definitions(sim_test PRIVATE
  HANDLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HANDLOOP_CLI="$<TARGET_FILE:handloop>")
handloop_add_unit_tests(sim_test 4 COST 70)

# The tracker's tests may link sim/ to render test frames; the tracker itself may not.
file(GLOB tracker_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tracker/*_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tracker/internal/*_test.cc)
if(tracker_test_sources)
  add_executable(tracker_test ${tracker_test_sources} ${CMAKE_CURRENT_SOURCE_DIR}/sim/test_hands.cc)
  target_include_directories(tracker_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(tracker_test PRIVATE handloop_tracker handloop_sim GTest::gtest_main
    GTest::gmock opencv_imgproc)
  handloop_add_unit_tests(tracker_test 5 COST 90)
endif()

# The AVX2 pair loops share no code with the rest of the program (simd_target.h).
if(HANDLOOP_HAVE_AVX2_LOOPS)
  add_test(NAME tracker_avx2_symbols COMMAND bash
    ${CMAKE_CURRENT_SOURCE_DIR}/tracker/internal/similarity_pairs_avx2_test.sh
    $<TARGET_FILE:handloop_tracker>)
  set_tests_properties(tracker_avx2_symbols PROPERTIES LABELS unit)
endif()

# The real tracker behind the harness (tools/adapter), run in the closed loop.
file(GLOB tools_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/adapter/*_test.cc)
add_executable(tools_test ${tools_test_sources})
target_include_directories(tools_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tools_test PRIVATE handloop_tracker_adapter GTest::gtest_main GTest::gmock)
handloop_add_unit_tests(tools_test 1 NEEDS_FOREST COST 20)

# Tests that run the handloop program itself.
add_executable(cli_test ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/cli_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/run_command_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/suite_command_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/compare_command_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/merge_command_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/track_command_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/dataset_command_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/forest_commands_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/ablation_command_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/staged_directory_test.cc
  ${PROJECT_SOURCE_DIR}/tools/cli/staged_directory.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/hand_places_test.cc ${PROJECT_SOURCE_DIR}/tools/cli/hand_places.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/meshes/committed_meshes_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/sim/test_hands.cc)
target_include_directories(cli_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cli_test PRIVATE handloop_sim GTest::gtest_main GTest::gmock
  nlohmann_json::nlohmann_json opencv_imgcodecs)
target_compile_definitions(cli_test PRIVATE HANDLOOP_CLI="$<TARGET_FILE:handloop>"
  HANDLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test handloop)
handloop_add_unit_tests(cli_test 3 NEEDS_FOREST COST 80)

# The scenario library: one CTest test per scenarios/*.yaml (label `scenario`), each
# `handloop run FILE --report BUILD/scenario_reports/NAME`; it fails when the verdict
# is not as the scenario expects. `ctest -L unit` leaves them out. Not in a sanitizer
# build: the closed loop is far too slow under AddressSanitizer.
if(NOT HANDLOOP_SANITIZE)
  file(GLOB scenario_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
  foreach(scenario_file IN LISTS scenario_files)
    get_filename_component(scenario_name ${scenario_file} NAME_WE)
    add_test(NAME scenario.${scenario_name}
      COMMAND handloop run ${scenario_file}
        --report ${PROJECT_BINARY_DIR}/scenario_reports/${scenario_name} --overwrite
        --baseline ${PROJECT_SOURCE_DIR}/scenarios/baselines/report.json)
    set_tests_properties(scenario.${scenario_name} PROPERTIES LABELS scenario TIMEOUT 300)
  endforeach()
  # Fault injection (scenarios/faults/, sim/faults.h): not in the regression suite nor
  # its baseline; each test fails on its recovery criteria.
  file(GLOB fault_scenario_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/faults/*.yaml)
  foreach(scenario_file IN LISTS fault_scenario_files)
    get_filename_component(scenario_name ${scenario_file} NAME_WE)
    add_test(NAME scenario.faults.${scenario_name}
      COMMAND handloop run ${scenario_file}
        --report ${PROJECT_BINARY_DIR}/scenario_reports/faults/${scenario_name} --overwrite)
    set_tests_properties(scenario.faults.${scenario_name} PROPERTIES LABELS scenario TIMEOUT 300)
  endforeach()
endif()

# Crash safety (label integration): handloop dataset and suite killed with SIGKILL at
# seeded random moments and restarted.
add_executable(crash_safety_test ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/crash_safety_test.cc)
target_include_directories(crash_safety_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(crash_safety_test PRIVATE handloop_sim GTest::gtest_main
  nlohmann_json::nlohmann_json opencv_imgcodecs)
target_compile_definitions(crash_safety_test PRIVATE HANDLOOP_CLI="$<TARGET_FILE:handloop>")
add_dependencies(crash_safety_test handloop)
gtest_discover_tests(crash_safety_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration
  TIMEOUT 300)

# A short soak (label integration; the 20,000-frame one is run by hand, sim/HARNESS.md):
# memory must stay flat over 600 frames.
if(NOT HANDLOOP_SANITIZE)
  add_test(NAME soak.short
    COMMAND handloop soak ${PROJECT_SOURCE_DIR}/scenarios/soak/soak.yaml --frames 600
      --report ${PROJECT_BINARY_DIR}/soak_short --overwrite)
  set_tests_properties(soak.short PROPERTIES LABELS integration TIMEOUT 300)
endif()

# find_package(handloop) from an installed tree, in a project of its own. Not in a
# sanitizer build: the consumer is built without the sanitizer runtime.
if(NOT HANDLOOP_SANITIZE)
  add_test(NAME package_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(package_consumer PROPERTIES LABELS integration)
endif()
