# A project outside handloop that uses its installed CMake package.
cmake_minimum_required(VERSION 3.22)
project(handloop_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(handloop REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE handloop::sim)
