cmake_minimum_required(VERSION 3.25)
# C is enabled on purpose: PCL's VTK dependency needs MPI::MPI_C (see DEPENDENCIES.md).
# The one version of the project: --version, version.hpp, the package config, the .deb,
# package.xml and CHANGELOG.md's top entry (checked by a test) all come from here.
project(intentguide VERSION 0.3.0 LANGUAGES C CXX
        DESCRIPTION "Shared-control teleoperation with intent recognition and haptic guidance"
        HOMEPAGE_URL "https://github.com/intentguide/intentguide")

option(INTENTGUIDE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(INTENTGUIDE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(INTENTGUIDE_WITH_PCL "Build the PCL perception pipeline (intentguide perceive)" ON)
option(INTENTGUIDE_WITH_TORCH "Build the LibTorch trainer (intentguide train)" ON)
option(INTENTGUIDE_WITH_ROS "Build the ROS 1 node (intentguide_node) and intentguide bag2trials" ON)
option(INTENTGUIDE_WITH_DDS "Build the ROS 2 node on Cyclone DDS (intentguide_ros2_node)" ON)
option(INTENTGUIDE_NATIVE "Build the inference kernel for the host CPU (-march=native)" ON)
option(INTENTGUIDE_BUILD_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(INTENTGUIDE_WERROR "Treat warnings as errors on the project's own targets" ON)
option(INTENTGUIDE_BUILD_EXAMPLES "Build examples/ in the tree (CI also builds them against the installed package)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every executable lands in build/bin (the README promises build/bin/intentguide).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(IntentguideDependencies)
include(IntentguideWarnings)

# intentguide/version.hpp, generated into the build tree and installed with the headers.
set(INTENTGUIDE_GENERATED_INCLUDE_DIR ${CMAKE_BINARY_DIR}/generated/include)
configure_file(cmake/templates/version.hpp.in ${INTENTGUIDE_GENERATED_INCLUDE_DIR}/intentguide/version.hpp @ONLY)

add_subdirectory(libs/core)
add_subdirectory(libs/robot)
add_subdirectory(libs/teleop)
add_subdirectory(libs/sim)
add_subdirectory(libs/report)
add_subdirectory(libs/features)
add_subdirectory(libs/intent)
add_subdirectory(libs/training)
add_subdirectory(libs/guidance)
add_subdirectory(libs/runtime)
add_subdirectory(libs/session)
add_subdirectory(libs/perception)
add_subdirectory(libs/experiments)
add_subdirectory(libs/ros2)
add_subdirectory(libs/console)
add_subdirectory(apps)
if(INTENTGUIDE_WITH_ROS)
  add_subdirectory(ros)
endif()
if(INTENTGUIDE_WITH_DDS)
  add_subdirectory(ros2)
endif()

if(INTENTGUIDE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(INTENTGUIDE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(INTENTGUIDE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(INTENTGUIDE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

include(IntentguideInstall)
include(IntentguidePackaging)
include(IntentguideDocs)
