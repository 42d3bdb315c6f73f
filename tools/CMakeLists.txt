# The real tracker behind the harness's interface: tools -> sim, tracker (DESIGN.md).
file(GLOB adapter_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adapter/*.cc)
add_library(handloop_tracker_adapter STATIC ${adapter_sources})
target_include_directories(handloop_tracker_adapter PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handloop_tracker_adapter PUBLIC handloop_sim handloop_tracker)
# Where the default forest is looked for (tools/adapter/tracker_adapter.h): ci/forest.sh
# trains it into the build tree; an install puts it beside the meshes.
target_compile_definitions(handloop_tracker_adapter PRIVATE
  HANDLOOP_BUILT_FOREST="${PROJECT_BINARY_DIR}/models/default.forest"
  HANDLOOP_INSTALLED_FOREST="${CMAKE_INSTALL_FULL_DATADIR}/handloop/models/default.forest")

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(handloop ${cli_sources})
# No opencv_imgcodecs (sim/png_files.h): its formats' libraries slowed every start.
target_link_libraries(handloop PRIVATE handloop_sim handloop_tracker_adapter CLI11::CLI11 nlohmann_json::nlohmann_json
  opencv_imgproc)
target_include_directories(handloop PRIVATE ${PROJECT_SOURCE_DIR})
# PCL only for handloop dataset --pcd (tools/cli/dataset_pcd.cc).
target_include_directories(handloop SYSTEM PRIVATE ${PCL_INCLUDE_DIR})
target_link_libraries(handloop PRIVATE ${PCL_IO_LIBRARY} ${PCL_COMMON_LIBRARY})
target_compile_definitions(handloop PRIVATE
  HANDLOOP_SOURCE_MESH_DIR="${PROJECT_SOURCE_DIR}/meshes"
  HANDLOOP_INSTALLED_MESH_DIR="${CMAKE_INSTALL_FULL_DATADIR}/handloop/meshes")
install(TARGETS handloop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(HANDLOOP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  add_executable(handloop_bench ${bench_sources})
  target_link_libraries(handloop_bench PRIVATE handloop_sim handloop_tracker benchmark::benchmark)
  target_include_directories(handloop_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(handloop_bench PRIVATE HANDLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HANDLOOP_BUILT_FOREST="${PROJECT_BINARY_DIR}/models/default.forest")
endif()
