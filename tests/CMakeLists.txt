find_package(GTest REQUIRED)
include(GoogleTest)

# ompl_grasp_add_test(<name> <sources...>): one GoogleTest executable, each TEST a ctest case.
function(ompl_grasp_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ompl_grasp::ompl_grasp GTest::gtest GTest::gtest_main pthread)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE OMPL_GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

ompl_grasp_add_test(test_state_spaces
  state_spaces/test_robot_model.cpp
  state_spaces/test_ik.cpp)
ompl_grasp_add_test(test_validity
  validity/test_collision.cpp
  validity/test_scene.cpp
  validity/test_hand.cpp
  validity/test_grasp_quality.cpp)
ompl_grasp_add_test(test_goals
  goals/test_primitives.cpp
  goals/test_approach_rules.cpp
  goals/test_goal_region.cpp)
ompl_grasp_add_test(test_ompl_plugins
  ompl_plugins/test_time_parameterization.cpp
  ompl_plugins/test_planners.cpp)

# find_package(ompl_grasp) from the install tree and the build tree.
add_test(NAME cmake_export
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(cmake_export PROPERTIES TIMEOUT 600)
