# libFuzzer targets, one per reader of outside data (fuzz/README.md). The libraries
# are instrumented by the top-level HANDLOOP_FUZZ flags; only these link libFuzzer.
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cc)
set(fuzz_targets)
foreach(fuzz_source IN LISTS fuzz_sources)
  get_filename_component(fuzz_name ${fuzz_source} NAME_WE)
  add_executable(${fuzz_name} ${fuzz_source} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_files.cc)
  target_include_directories(${fuzz_name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${fuzz_name} PRIVATE handloop_sim handloop_tracker)
  target_compile_definitions(${fuzz_name} PRIVATE HANDLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${fuzz_name} PRIVATE -fsanitize=fuzzer)
  list(APPEND fuzz_targets ${fuzz_name})
endforeach()

# handloop merge reads its shards itself: the command is fuzzed as the program runs it.
target_sources(merge_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli/merge_command.cc
  ${PROJECT_SOURCE_DIR}/tools/cli/staged_directory.cc)
target_link_libraries(merge_fuzzer PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)

add_custom_target(fuzz_targets DEPENDS ${fuzz_targets})
