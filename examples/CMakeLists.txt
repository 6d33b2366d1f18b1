# Examples and command-line tools (installed).
add_executable(ompl_grasp_demo ompl_grasp_demo.cpp)
target_link_libraries(ompl_grasp_demo PRIVATE ompl_grasp::ompl_grasp)
target_compile_options(ompl_grasp_demo PRIVATE -Wall -Wextra)
install(TARGETS ompl_grasp_demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
