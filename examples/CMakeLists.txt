# Example programs built against intentguide as a user builds them:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build build-examples
# In the project's own build (INTENTGUIDE_BUILD_EXAMPLES) the same file uses the in-tree targets.
cmake_minimum_required(VERSION 3.25)
if(NOT TARGET intentguide::intent)
  project(intentguide_examples LANGUAGES CXX)
  find_package(intentguide 0.3 CONFIG REQUIRED COMPONENTS intent guidance session sim)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
endif()

# The README's quick start: the shipped intent method on a trial file.
add_executable(quick_start quick_start.cpp)
target_link_libraries(quick_start PRIVATE intentguide::intent)

# The shipped model on a trial file, the goal over time: needs only intentguide::intent.
add_executable(goal_over_time goal_over_time.cpp)
target_link_libraries(goal_over_time PRIVATE intentguide::intent)

# A predictor of your own in the session core, driven by the simulated operator.
add_executable(custom_predictor custom_predictor.cpp)
target_link_libraries(custom_predictor PRIVATE intentguide::session intentguide::sim)

# Guidance alone, fed poses: potentials and force shaping.
add_executable(guidance_loop guidance_loop.cpp)
target_link_libraries(guidance_loop PRIVATE intentguide::guidance)

if(TARGET intentguide::warnings)  # in the project's build: its warning set, binaries in build/examples (tests/examples)
  foreach(example quick_start goal_over_time custom_predictor guidance_loop)
    target_link_libraries(${example} PRIVATE intentguide::warnings)
    set_target_properties(${example} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
  endforeach()
endif()
