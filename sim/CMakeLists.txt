# handloop::sim: the simulated world (rig, skinning, mesh generation, renderer).
# Public headers sit in sim/; sim/internal/ holds the implementation's own units.
file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
file(GLOB sim_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)

# The built-in sensor profiles, compiled in as text.
set(HANDLOOP_SENSOR_PROFILE_ENTRIES "")
foreach(profile ideal senz3d senz3d_harsh)
  set(profile_file ${CMAKE_CURRENT_SOURCE_DIR}/sensor_profiles/${profile}.yaml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${profile_file})
  file(READ ${profile_file} profile_text)
  string(APPEND HANDLOOP_SENSOR_PROFILE_ENTRIES
    "      {\"${profile}\", R\"handloop_profile(${profile_text})handloop_profile\"},\n")
endforeach()
configure_file(internal/sensor_profile_data.cc.in
  ${CMAKE_CURRENT_BINARY_DIR}/sensor_profile_data.cc @ONLY)
list(APPEND sim_sources ${CMAKE_CURRENT_BINARY_DIR}/sensor_profile_data.cc)

# What report.json says about the build: the commit at configure time (re-run cmake
# to refresh it), the compiler and the flags. Only this one file depends on them.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse HEAD
  OUTPUT_VARIABLE HANDLOOP_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE git_result ERROR_QUIET)
if(NOT git_result EQUAL 0)
  set(HANDLOOP_GIT_COMMIT "")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
get_directory_property(directory_options COMPILE_OPTIONS)
string(JOIN " " HANDLOOP_COMPILE_FLAGS ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}
  ${directory_options})
string(STRIP "${HANDLOOP_COMPILE_FLAGS}" HANDLOOP_COMPILE_FLAGS)
configure_file(internal/build_info.cc.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc @ONLY)
list(APPEND sim_sources ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc)

add_library(handloop_sim ${sim_sources})
add_library(handloop::sim ALIAS handloop_sim)
set_target_properties(handloop_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME handloop_sim)
target_include_directories(handloop_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/handloop>)
target_link_libraries(handloop_sim
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE embree nlohmann_json::nlohmann_json opencv_imgproc assimp::assimp yaml-cpp
          VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore Threads::Threads PNG::PNG
          xxhash::xxhash)

install(TARGETS handloop_sim EXPORT handloopTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${sim_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handloop/sim)
