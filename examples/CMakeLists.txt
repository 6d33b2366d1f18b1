# Examples and command-line tools. The tools (ompl_grasp_plan, ompl_grasp_benchmark) are installed; the per-shape
# examples and embed_in_existing_app are run by ctest (tests/CMakeLists.txt, "examples" block).
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# The programs reuse the programs' precompiled header (ompl_grasp_program_pch, top-level CMakeLists.txt).

# Code shared by the tools (and their tests): planner allocation, execution trajectory, JSON, common options,
# physics check.
set(OMPL_GRASP_TOOLS_SOURCES tools/PlanRunner.cpp tools/Execution.cpp tools/Summary.cpp tools/JsonWriter.cpp
  tools/CommonOptions.cpp tools/Physics.cpp)
set(OMPL_GRASP_TOOLS_DEFINITIONS "")
# The HTML report is written by another part of the project; use it when both files are there.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/HtmlReport.h AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/HtmlReport.cpp)
  list(APPEND OMPL_GRASP_TOOLS_SOURCES tools/HtmlReport.cpp tools/HtmlReportPage.cpp)
  list(APPEND OMPL_GRASP_TOOLS_DEFINITIONS OMPL_GRASP_HAVE_HTML_REPORT)
endif()
add_library(ompl_grasp_tools STATIC ${OMPL_GRASP_TOOLS_SOURCES})
target_include_directories(ompl_grasp_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
ompl_grasp_sanitize_library(ompl_grasp_tools)
target_link_libraries(ompl_grasp_tools PUBLIC ompl_grasp::ompl_grasp CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
# --validate-physics: MuJoCo lift and shake (ompl_grasp_physics exists only with OMPL_GRASP_WITH_MUJOCO)
if(OMPL_GRASP_WITH_MUJOCO AND TARGET ompl_grasp::ompl_grasp_physics)
  target_link_libraries(ompl_grasp_tools PUBLIC ompl_grasp::ompl_grasp_physics)
  target_compile_definitions(ompl_grasp_tools PUBLIC OMPL_GRASP_HAVE_PHYSICS)
endif()
target_compile_definitions(ompl_grasp_tools PUBLIC ${OMPL_GRASP_TOOLS_DEFINITIONS})
target_compile_options(ompl_grasp_tools PRIVATE -Wall -Wextra)
set_target_properties(ompl_grasp_tools PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Installed command-line tools.
foreach(tool ompl_grasp_plan ompl_grasp_benchmark)
  add_executable(${tool} ${tool}.cpp)
  target_link_libraries(${tool} PRIVATE ompl_grasp_tools CLI11::CLI11)
  target_compile_options(${tool} PRIVATE -Wall -Wextra)
  target_precompile_headers(${tool} REUSE_FROM ompl_grasp_program_pch)
  set_target_properties(${tool} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endforeach()
# ompl_grasp_abstract: a mesh or point cloud into primitives (ObjectAbstractor)
add_executable(ompl_grasp_abstract ompl_grasp_abstract.cpp)
target_link_libraries(ompl_grasp_abstract PRIVATE ompl_grasp::ompl_grasp CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(ompl_grasp_abstract PRIVATE -Wall -Wextra)
target_precompile_headers(ompl_grasp_abstract REUSE_FROM ompl_grasp_program_pch)
set_target_properties(ompl_grasp_abstract PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# ompl_grasp_conveyor: sort a stream of objects from a moving belt into bins (issue 16, docs/CLI.md)
add_executable(ompl_grasp_conveyor ompl_grasp_conveyor.cpp tools/Conveyor.cpp tools/ConveyorStream.cpp
  tools/ConveyorPhysics.cpp tools/ConveyorHtml.cpp)
target_link_libraries(ompl_grasp_conveyor PRIVATE ompl_grasp_tools CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(ompl_grasp_conveyor PRIVATE -Wall -Wextra)
target_precompile_headers(ompl_grasp_conveyor REUSE_FROM ompl_grasp_program_pch)
target_compile_definitions(ompl_grasp_conveyor PRIVATE OMPL_GRASP_DATA_DIR="${OMPL_GRASP_DATA_DIR}")
set_target_properties(ompl_grasp_conveyor PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS ompl_grasp_plan ompl_grasp_benchmark ompl_grasp_abstract ompl_grasp_conveyor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Short examples: one per primitive shape, a mesh object, and adding GraspGoalRegion to an existing SimpleSetup.
foreach(example shape_sphere shape_ellipsoid shape_box shape_cylinder shape_capsule shape_cone shape_truncated_cone
                shape_convex_polyhedron
                mesh_object embed_in_existing_app)
  add_executable(example_${example} ${example}.cpp)
  target_link_libraries(example_${example} PRIVATE ompl_grasp::ompl_grasp)
  target_compile_options(example_${example} PRIVATE -Wall -Wextra)
  target_precompile_headers(example_${example} REUSE_FROM ompl_grasp_program_pch)
  target_compile_definitions(example_${example} PRIVATE OMPL_GRASP_DATA_DIR="${OMPL_GRASP_DATA_DIR}")
endforeach()
