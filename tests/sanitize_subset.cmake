# Labels the fast subset of the tests that CI runs in the sanitized build (`ctest -L sanitize_subset`,
# scripts/run-tests.sh --sanitize-subset): the kernels and loaders (test_state_spaces, test_validity) and one case
# per planner (BiGraspRRT, GraspRRT, RRTConnect with the goal region) on the cylinder. Two randomized cross-checks
# that take minutes under the sanitizers are left to the full sanitized run (scripts/run-tests.sh --sanitize).
# ctest reads this file after the gtest_discover_tests() include files, whose <target>_TESTS lists it uses.
set(ompl_grasp_subset_slow "^(BarrettHand\\.TargetDistanceBoundChangesNothing|SqueezeBalance\\.FastPathAgreesWithClp)$")
foreach(name IN LISTS test_state_spaces_TESTS test_validity_TESTS)
  if(NOT name MATCHES "${ompl_grasp_subset_slow}")
    set_tests_properties("${name}" PROPERTIES LABELS sanitize_subset)
  endif()
endforeach()
foreach(name IN LISTS test_goals_TESTS test_ompl_plugins_TESTS)
  # value-parameterized names end in "/<param>", followed by "  # GetParam() = ..." in recent CMake versions
  if(name MATCHES "^BundledScenes/(PlannersOnScene|StockPlannerOnScene)\\.[A-Za-z]+/shape_cylinder( |$)")
    set_tests_properties("${name}" PROPERTIES LABELS sanitize_subset)
  endif()
endforeach()
