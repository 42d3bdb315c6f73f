# handloop::tracker: the detection-guided hand tracker. Depends on OpenCV and Eigen
# only: never on sim/ (DESIGN.md), so it sees nothing but depth.
file(GLOB tracker_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
file(GLOB tracker_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)

# The AVX2 build of the pair loops (internal/simd_target.h), on x86-64 with GCC or
# Clang: a target region in its own translation unit, not in a unity batch.
set(avx2_loops ${CMAKE_CURRENT_SOURCE_DIR}/internal/similarity_pairs_avx2.cc)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(HANDLOOP_HAVE_AVX2_LOOPS ON)
  set_source_files_properties(${avx2_loops} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
else()
  set(HANDLOOP_HAVE_AVX2_LOOPS OFF)
  list(REMOVE_ITEM tracker_sources ${avx2_loops})
endif()

add_library(handloop_tracker ${tracker_sources})
if(HANDLOOP_HAVE_AVX2_LOOPS)
  target_compile_definitions(handloop_tracker PRIVATE HANDLOOP_HAVE_AVX2_LOOPS)
endif()
set(HANDLOOP_HAVE_AVX2_LOOPS ${HANDLOOP_HAVE_AVX2_LOOPS} PARENT_SCOPE)  # for tests/
add_library(handloop::tracker ALIAS handloop_tracker)
set_target_properties(handloop_tracker PROPERTIES EXPORT_NAME tracker OUTPUT_NAME handloop_tracker)
target_include_directories(handloop_tracker PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/handloop>)
target_link_libraries(handloop_tracker PUBLIC Eigen3::Eigen opencv_core PRIVATE opencv_imgproc)

install(TARGETS handloop_tracker EXPORT handloopTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${tracker_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handloop/tracker)
