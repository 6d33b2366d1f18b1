# A tiny consumer of the installed (or build-tree) ompl_grasp package.
cmake_minimum_required(VERSION 3.16)
project(ompl_grasp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ompl_grasp REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ompl_grasp::ompl_grasp)
