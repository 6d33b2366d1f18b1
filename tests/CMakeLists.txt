find_package(GTest REQUIRED)
include(GoogleTest)

# The test programs' shared precompiled header: the library's third-party headers and gtest (its GTEST_* defines
# come from GTest::gtest), parsed once for all test programs instead of once per test source.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/ompl_grasp_test_pch.cpp CONTENT "")
add_library(ompl_grasp_test_pch OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_BINARY_DIR}/ompl_grasp_test_pch.cpp)
target_link_libraries(ompl_grasp_test_pch PRIVATE ompl_grasp::ompl_grasp GTest::gtest)
target_compile_options(ompl_grasp_test_pch PRIVATE -Wall -Wextra)
target_precompile_headers(ompl_grasp_test_pch PRIVATE ${OMPL_GRASP_PCH_HEADERS} <gtest/gtest.h>)

# ompl_grasp_add_test(<name> <sources...>): one GoogleTest executable, each TEST a ctest case.
function(ompl_grasp_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ompl_grasp::ompl_grasp GTest::gtest GTest::gtest_main pthread)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_precompile_headers(${name} REUSE_FROM ompl_grasp_test_pch)
  target_compile_definitions(${name} PRIVATE OMPL_GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

ompl_grasp_add_test(test_state_spaces
  state_spaces/test_robot_model.cpp
  state_spaces/test_hand_description.cpp
  state_spaces/test_ik.cpp)
ompl_grasp_add_test(test_validity
  validity/test_collision.cpp
  validity/test_scene.cpp
  validity/test_mesh.cpp
  validity/test_hand.cpp
  validity/test_grasp_quality.cpp
  validity/test_grasp_quality_fastlp.cpp)
# replaces the global operator new/delete: its own executable
ompl_grasp_add_test(test_grasp_quality_alloc
  validity/test_grasp_quality_alloc.cpp)
# CertifiedMotionValidator; its allocation test replaces operator new too
ompl_grasp_add_test(test_certified_motion validity/test_certified_motion.cpp)
ompl_grasp_add_test(test_certified_motion_alloc validity/test_certified_motion_alloc.cpp)
if(OMPL_GRASP_TEST_SUBSET)
  # the sanitize_subset label's planner cases only (tests/sanitize_subset.cmake)
  ompl_grasp_add_test(test_goals goals/test_goal_region.cpp)
  ompl_grasp_add_test(test_ompl_plugins ompl_plugins/test_planners.cpp)
else()
  ompl_grasp_add_test(test_goals
    goals/test_primitives.cpp
    goals/test_approach_rules.cpp
    goals/test_goal_region.cpp
    goals/test_post_grasp.cpp
    goals/test_object_abstraction.cpp
    goals/test_polyhedron_rules.cpp)
  ompl_grasp_add_test(test_ompl_plugins
    ompl_plugins/test_time_parameterization.cpp
    ompl_plugins/test_time_optimal.cpp
    ompl_plugins/test_path_shortcut.cpp
    ompl_plugins/test_planners.cpp
    ompl_plugins/test_problem_start.cpp
    ompl_plugins/test_mesh_planning.cpp
    ompl_plugins/test_mesh_targets.cpp
    ompl_plugins/test_polyhedron_targets.cpp
    ompl_plugins/test_robots.cpp
    ompl_plugins/test_interception.cpp)
endif()

# scripts/run-benchmarks.sh rejects bad run counts before building anything
add_test(NAME run_benchmarks_bad_arguments
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_run_benchmarks_args.sh ${PROJECT_SOURCE_DIR})

# bench/physics_rate refuses bad options with exit 2 and a message naming them
if(TARGET physics_rate)
  add_test(NAME physics_rate_bad_arguments
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_physics_rate_args.sh $<TARGET_FILE:physics_rate>)
endif()

# bench/size_sweep (a measurement program: not in CI's build) refuses bad options the same way
if(TARGET size_sweep)
  add_test(NAME size_sweep_bad_arguments
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_size_sweep_args.sh $<TARGET_FILE:size_sweep>)
endif()

# the bundled URDF passes urdfdom's own checker
find_program(CHECK_URDF check_urdf)
if(CHECK_URDF)
  add_test(NAME check_urdf_wam7_bh280 COMMAND ${CHECK_URDF} ${PROJECT_SOURCE_DIR}/robots/wam7_bh280.urdf)
  add_test(NAME check_urdf_panda COMMAND ${CHECK_URDF} ${PROJECT_SOURCE_DIR}/robots/panda.urdf)
  add_test(NAME check_urdf_ur5e_2f85 COMMAND ${CHECK_URDF} ${PROJECT_SOURCE_DIR}/robots/ur5e_2f85.urdf)
endif()

# the self-contained HTML plan report (+ headless Chromium render check)
add_subdirectory(html)

# find_package(ompl_grasp) from the install tree and the build tree.
add_test(NAME cmake_export
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(cmake_export PROPERTIES TIMEOUT 600)

# ---- examples (cli helper) ----
# Command-line tools, per-shape examples and the embedding example (targets from examples/).
if(TARGET ompl_grasp_tools)
  find_package(nlohmann_json 3 REQUIRED)
  ompl_grasp_add_test(test_examples examples/test_plan_runner.cpp examples/test_certify_execution.cpp)
  target_link_libraries(test_examples PRIVATE ompl_grasp_tools nlohmann_json::nlohmann_json)
  add_test(NAME examples_plan_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_cli.sh $<TARGET_FILE:ompl_grasp_plan>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/examples_plan_cli)
  add_test(NAME examples_benchmark_log
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_benchmark_log.sh $<TARGET_FILE:ompl_grasp_benchmark>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/examples_benchmark_log)
  add_test(NAME examples_abstract_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_abstract_cli.sh $<TARGET_FILE:ompl_grasp_abstract>
            ${CMAKE_CURRENT_BINARY_DIR}/examples_abstract_cli)
  ompl_grasp_add_test(test_conveyor examples/test_conveyor_stream.cpp ${PROJECT_SOURCE_DIR}/examples/tools/Conveyor.cpp
    ${PROJECT_SOURCE_DIR}/examples/tools/ConveyorStream.cpp ${PROJECT_SOURCE_DIR}/examples/tools/ConveyorPhysics.cpp
    ${PROJECT_SOURCE_DIR}/examples/tools/ConveyorHtml.cpp)
  target_link_libraries(test_conveyor PRIVATE ompl_grasp_tools nlohmann_json::nlohmann_json)
  add_test(NAME examples_conveyor_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_conveyor.sh $<TARGET_FILE:ompl_grasp_conveyor>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/examples_conveyor_cli)
  # the animated page of a short run (replayed in MuJoCo where built), rendered in headless Chromium
  set(conveyor_html_physics "")
  if(OMPL_GRASP_WITH_MUJOCO)
    set(conveyor_html_physics "--validate-physics")
  endif()
  set(conveyor_html_dir ${CMAKE_CURRENT_BINARY_DIR}/examples_conveyor_html)
  add_test(NAME examples_conveyor_html
    COMMAND bash -c "mkdir -p ${conveyor_html_dir} && $<TARGET_FILE:ompl_grasp_conveyor> --robot ${PROJECT_SOURCE_DIR}/robots/wam7_bh280.urdf --scene ${PROJECT_SOURCE_DIR}/scenes/conveyor.yaml --belt-speed 0.1 --objects 2 --seed 2 --modelled-attempt-time 0.25 ${conveyor_html_physics} --html ${conveyor_html_dir}/conveyor.html > ${conveyor_html_dir}/run.txt && grep -q 'object:object_1' ${conveyor_html_dir}/conveyor.html && bash ${CMAKE_CURRENT_SOURCE_DIR}/html/check_html_chromium.sh --page ${conveyor_html_dir}/conveyor.html ${conveyor_html_dir}/chromium")
  set_tests_properties(examples_conveyor_html PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  set_tests_properties(examples_plan_cli examples_benchmark_log examples_abstract_cli examples_conveyor_cli
    PROPERTIES TIMEOUT 600)
  foreach(example shape_sphere shape_ellipsoid shape_box shape_cylinder shape_capsule shape_cone
                  shape_truncated_cone shape_convex_polyhedron mesh_object embed_in_existing_app)
    add_test(NAME example_${example} COMMAND example_${example} ${PROJECT_SOURCE_DIR})
    set_tests_properties(example_${example} PROPERTIES TIMEOUT 120)
  endforeach()
endif()
# ---- end examples ----

# ---- Python module (python/tests, pytest with Debian's /usr/bin/python3) ----
if(TARGET ompl_grasp_python)
  foreach(case api cli_equivalence threads abstract sweep)
    add_test(NAME python_${case}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests/test_${case}.py)
    set_tests_properties(python_${case} PROPERTIES TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OMPL_GRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMPL_GRASP_PLAN=$<TARGET_FILE:ompl_grasp_plan>")
  endforeach()
endif()

if(OMPL_GRASP_WITH_MUJOCO)
  ompl_grasp_add_test(test_physics validity/test_physics.cpp)
  target_link_libraries(test_physics PRIVATE ompl_grasp::ompl_grasp_physics)
endif()

# ctest label sanitize_subset (the sanitized subset CI runs): read after the discovered test lists above
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/sanitize_subset.cmake)
