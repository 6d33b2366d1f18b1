cmake_minimum_required(VERSION 3.16)
project(ompl_grasp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OMPL_GRASP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OMPL_GRASP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(OMPL_GRASP_BUILD_EXAMPLES "Build the examples and command-line tools" ON)
option(OMPL_GRASP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# OFF: only the libraries are instrumented, the test and tool programs link the sanitizer runtime but are compiled
# plainly (the checks cover the library code the tests call; instrumented test code costs 2.7x its compile time)
option(OMPL_GRASP_SANITIZE_PROGRAMS "With OMPL_GRASP_SANITIZE: instrument the test and tool programs too" ON)
# ON: test_goals and test_ompl_plugins are built from the sources of the sanitized CI subset only
option(OMPL_GRASP_TEST_SUBSET "Build only the test sources of the sanitize_subset label" OFF)

# Python module ompl_grasp (python/, pybind11): built against Debian's /usr/bin/python3 unless Python_EXECUTABLE is
# given (not whatever python3 comes first on PATH); default ON when pybind11 (Debian pybind11-dev) is found and the
# examples' tools are built, OFF in a sanitized build (an ASan module cannot be loaded by an uninstrumented python3).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the ompl_grasp module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
set(_ompl_grasp_python_default OFF)
if(pybind11_FOUND AND OMPL_GRASP_BUILD_EXAMPLES AND NOT OMPL_GRASP_SANITIZE)
  set(_ompl_grasp_python_default ON)
endif()
option(OMPL_GRASP_BUILD_PYTHON "Build the Python module ompl_grasp (needs pybind11 and the examples' tools)"
  ${_ompl_grasp_python_default})

set(OMPL_GRASP_SANITIZER_FLAGS -fsanitize=address,undefined)
set(OMPL_GRASP_SANITIZER_COMPILE_FLAGS ${OMPL_GRASP_SANITIZER_FLAGS} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
# UBSan checks left out of the instrumentation (a comma-separated -fno-sanitize list). CI's fast subset leaves out
# alignment,null,vptr: they instrument every memory access and double GCC's compile time under UBSan
# (GraspGoalRegion.cpp 18.5 -> 10 s); ASan still faults on a null access. The full sanitized build keeps them all.
set(OMPL_GRASP_SANITIZER_EXCLUDE "" CACHE STRING "UBSan checks not instrumented in the sanitized build, e.g. alignment,null,vptr")
if(OMPL_GRASP_SANITIZER_EXCLUDE)
  list(APPEND OMPL_GRASP_SANITIZER_COMPILE_FLAGS -fno-sanitize=${OMPL_GRASP_SANITIZER_EXCLUDE})
endif()
# GCC's sanitizers make -Wmaybe-uninitialized report false positives (its manual says so; here inside
# libstdc++'s <regex>): off in this build only, the Release build keeps it
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND OMPL_GRASP_SANITIZER_COMPILE_FLAGS -Wno-maybe-uninitialized)
endif()
if(OMPL_GRASP_SANITIZE)
  if(OMPL_GRASP_SANITIZE_PROGRAMS)
    add_compile_options(${OMPL_GRASP_SANITIZER_COMPILE_FLAGS})
  endif()
  add_link_options(${OMPL_GRASP_SANITIZER_FLAGS})
endif()
# ompl_grasp_sanitize_library(<target>): instruments a library of ours when the programs are not (see above).
function(ompl_grasp_sanitize_library target)
  if(OMPL_GRASP_SANITIZE AND NOT OMPL_GRASP_SANITIZE_PROGRAMS)
    target_compile_options(${target} PRIVATE ${OMPL_GRASP_SANITIZER_COMPILE_FLAGS})
  endif()
endfunction()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Qhull REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)

set(OMPL_GRASP_SOURCES
  state_spaces/RobotModel.cpp
  state_spaces/HandDescription.cpp
  state_spaces/ShapeSpec.cpp
  state_spaces/IkSolver.cpp
  state_spaces/ArmStateSpace.cpp
  validity/Shape.cpp
  validity/Mesh.cpp
  validity/PointCloud.cpp
  validity/Scene.cpp
  validity/SceneWriter.cpp
  validity/CollisionScene.cpp
  validity/ArmValidityChecker.cpp
  validity/CertifiedMotionValidator.cpp
  validity/CertifiedMotionBounds.cpp
  validity/AttachedObject.cpp
  validity/grasp_quality.cpp
  validity/grasp_quality_lp.cpp
  validity/grasp_quality_simplex.cpp
  validity/grasp_quality_epsilon.cpp
  validity/BarrettHand.cpp
  validity/HandModel.cpp
  validity/ParallelJawHand.cpp
  validity/MultiFingerHand.cpp
  validity/GraspScorer.cpp
  validity/GraspValidityChecker.cpp
  goals/ConvexPolyhedron.cpp
  goals/Primitive.cpp
  goals/ApproachRules.cpp
  goals/PolyhedronApproachRules.cpp
  goals/GraspTarget.cpp
  goals/GraspGoalRegion.cpp
  goals/GraspGoalSlide.cpp
  goals/GraspGoalQueries.cpp
  goals/PostGraspMotion.cpp
  goals/ObjectAbstraction.cpp
  goals/PrimitiveFit.cpp
  ompl_plugins/GraspProblem.cpp
  ompl_plugins/GraspApproach.cpp
  ompl_plugins/BiGraspRRT.cpp
  ompl_plugins/GraspRRT.cpp
  ompl_plugins/TimeParameterization.cpp
  ompl_plugins/Trajectory.cpp
  ompl_plugins/TimeOptimal.cpp
  ompl_plugins/PathShortcut.cpp
  ompl_plugins/TrajectoryCertification.cpp
  ompl_plugins/Interception.cpp
)

add_library(ompl_grasp SHARED ${OMPL_GRASP_SOURCES})
add_library(ompl_grasp::ompl_grasp ALIAS ompl_grasp)
set_target_properties(ompl_grasp PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  EXPORT_NAME ompl_grasp)
target_compile_options(ompl_grasp PRIVATE -Wall -Wextra)
ompl_grasp_sanitize_library(ompl_grasp)
# Eigen's heap convention of the Debian libraries we link (libompl, libfcl: built for baseline x86-64 / arm64 with
# glibc and no sanitizer, so EIGEN_MAX_ALIGN_BYTES 16 and malloc used directly). Eigen derives it per translation
# unit: -fsanitize=address (__SANITIZE_ADDRESS__) or -mavx and up switch it to handmade_aligned_malloc, and since
# Eigen's inline functions in our code and theirs are merged at run time, memory one side allocates the other frees
# with the other convention. Pinned for every build type, PUBLIC so consumers and our own programs compile the same.
if(CMAKE_SIZEOF_VOID_P EQUAL 8)
  target_compile_definitions(ompl_grasp PUBLIC EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
# A sanitized libompl_grasp needs the sanitizer runtime linked into every program that uses it, consumers too.
if(OMPL_GRASP_SANITIZE)
  target_link_options(ompl_grasp INTERFACE ${OMPL_GRASP_SANITIZER_FLAGS})
endif()
target_include_directories(ompl_grasp
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(ompl_grasp SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(ompl_grasp
  PUBLIC ${OMPL_LIBRARIES} fcl Eigen3::Eigen
  PRIVATE ${urdfdom_LIBRARIES} yaml-cpp Qhull::qhull_r PkgConfig::CLP assimp::assimp)
target_include_directories(ompl_grasp SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})

# Precompiled headers: the heavy third-party headers most of our sources include (Eigen, OMPL and the boost under it,
# the standard library) are parsed once per target instead of once per source file (docs/BENCHMARKS.md, "CI build
# time"). PRIVATE and never exported, so a build detail: consumers compile the installed headers without it;
# -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON builds without (to catch a missing #include the PCH would hide). FCL is left
# out: its headers made the PCH 230 MB instead of 170 and loading it cost more than parsing FCL where it is used.
set(OMPL_GRASP_PCH_HEADERS
  <algorithm> <cmath> <functional> <limits> <map> <memory> <sstream> <string> <utility> <vector>
  <Eigen/Core> <Eigen/Geometry>
  <ompl/base/SpaceInformation.h> <ompl/base/Planner.h> <ompl/base/goals/GoalSampleableRegion.h>
  <ompl/geometric/PathGeometric.h> <ompl/geometric/SimpleSetup.h> <ompl/util/RandomNumbers.h>)
target_precompile_headers(ompl_grasp PRIVATE ${OMPL_GRASP_PCH_HEADERS})
# The programs' (examples, benchmarks, tools) shared precompiled header: GCC refuses a PCH built with other -fpie/-fPIC
# settings or without a macro defined when it was built (ompl_grasp_EXPORTS), so not the library's; built only when a
# program reuses it. ompl_grasp_physics and ompl_grasp_tools (few sources, -fPIC) have none.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/ompl_grasp_program_pch.cpp CONTENT "")
add_library(ompl_grasp_program_pch OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_BINARY_DIR}/ompl_grasp_program_pch.cpp)
target_link_libraries(ompl_grasp_program_pch PRIVATE ompl_grasp)
target_compile_options(ompl_grasp_program_pch PRIVATE -Wall -Wextra)
target_precompile_headers(ompl_grasp_program_pch PRIVATE ${OMPL_GRASP_PCH_HEADERS})

# ---- install and package config (build tree and install tree) ----
install(TARGETS ompl_grasp EXPORT ompl_graspTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/ompl_grasp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY robots scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/ompl_grasp)
set(OMPL_GRASP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ompl_grasp)
install(EXPORT ompl_graspTargets NAMESPACE ompl_grasp:: DESTINATION ${OMPL_GRASP_CMAKE_DIR})
export(EXPORT ompl_graspTargets NAMESPACE ompl_grasp:: FILE ${CMAKE_CURRENT_BINARY_DIR}/ompl_graspTargets.cmake)
configure_package_config_file(cmake/ompl_grasp-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ompl_grasp-config.cmake
  INSTALL_DESTINATION ${OMPL_GRASP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ompl_grasp-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ompl_grasp-config.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ompl_grasp-config-version.cmake DESTINATION ${OMPL_GRASP_CMAKE_DIR})

option(OMPL_GRASP_WITH_MUJOCO "Build ompl_grasp_physics (MuJoCo lift-and-shake validation)" ON)
if(OMPL_GRASP_WITH_MUJOCO)
  find_package(mujoco QUIET)
  if(NOT mujoco_FOUND)
    message(STATUS "MuJoCo not found: ompl_grasp_physics disabled")
    set(OMPL_GRASP_WITH_MUJOCO OFF CACHE BOOL "" FORCE)
  endif()
endif()
if(OMPL_GRASP_WITH_MUJOCO)
  add_library(ompl_grasp_physics SHARED validity/PhysicsValidation.cpp validity/PhysicsModel.cpp validity/PhysicsMotion.cpp
    validity/PhysicsHand.cpp validity/PhysicsReplay.cpp)
  add_library(ompl_grasp::ompl_grasp_physics ALIAS ompl_grasp_physics)
  set_target_properties(ompl_grasp_physics PROPERTIES VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} EXPORT_NAME ompl_grasp_physics)
  target_compile_options(ompl_grasp_physics PRIVATE -Wall -Wextra)
  ompl_grasp_sanitize_library(ompl_grasp_physics)
  target_link_libraries(ompl_grasp_physics PUBLIC ompl_grasp PRIVATE mujoco::mujoco)
  install(TARGETS ompl_grasp_physics EXPORT ompl_graspTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

set(OMPL_GRASP_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})

if(OMPL_GRASP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(OMPL_GRASP_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "OMPL_GRASP_BUILD_PYTHON=ON needs pybind11 (Debian pybind11-dev)")
  endif()
  if(NOT OMPL_GRASP_BUILD_EXAMPLES)
    message(FATAL_ERROR "OMPL_GRASP_BUILD_PYTHON=ON needs OMPL_GRASP_BUILD_EXAMPLES=ON (it wraps the tools library)")
  endif()
  add_subdirectory(python)
endif()
if(OMPL_GRASP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(OMPL_GRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
