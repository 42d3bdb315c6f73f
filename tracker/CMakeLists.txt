# handloop::tracker: the detection-guided hand tracker. Depends on OpenCV and Eigen
# only: never on sim/ (DESIGN.md), so it sees nothing but depth.
file(GLOB tracker_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
file(GLOB tracker_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)

add_library(handloop_tracker ${tracker_sources})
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
