cmake_minimum_required(VERSION 3.25)
# C is enabled on purpose: PCL's VTK dependency needs MPI::MPI_C (see DEPENDENCIES.md).
project(intentguide VERSION 0.1.0 LANGUAGES C CXX)

option(INTENTGUIDE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(INTENTGUIDE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(INTENTGUIDE_WITH_PCL "Build the PCL perception module" OFF)
option(INTENTGUIDE_WITH_TORCH "Build the LibTorch trainer (intentguide train)" ON)
option(INTENTGUIDE_WITH_ROS "Build the ROS 1 node" OFF)
option(INTENTGUIDE_NATIVE "Build the inference kernel for the host CPU (-march=native)" ON)
option(INTENTGUIDE_WERROR "Treat warnings as errors on the project's own targets" ON)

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
include(IntentguideDependencies)
include(IntentguideWarnings)

add_subdirectory(libs/core)
add_subdirectory(libs/robot)
add_subdirectory(libs/teleop)
add_subdirectory(libs/sim)
add_subdirectory(libs/report)
add_subdirectory(libs/features)
add_subdirectory(libs/intent)
add_subdirectory(libs/training)
add_subdirectory(apps)

if(INTENTGUIDE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(INTENTGUIDE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
