# Warnings for the project's own targets only (third-party headers are SYSTEM).
add_library(intentguide_warnings INTERFACE)
add_library(intentguide::warnings ALIAS intentguide_warnings)
target_compile_options(intentguide_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  $<$<BOOL:${INTENTGUIDE_WERROR}>:-Werror>)

# intentguide_module(NAME SOURCES... DEPS ...): one library per concern, aliased intentguide::NAME
# (the same name an installed package exports). Headers live in include/intentguide/NAME/.
# The warning set is a build-only requirement: it never reaches an installed target's users.
function(intentguide_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(intentguide_${name} ${ARG_SOURCES})
  add_library(intentguide::${name} ALIAS intentguide_${name})
  target_include_directories(intentguide_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # intentguide::kdl / ::pcl are made anew by the installed config (IntentguideWrappers.cmake):
  # a static library names them to its users as they are, not as this build's paths.
  set(private_deps "")
  foreach(dep IN LISTS ARG_PRIVATE_DEPS)
    if(dep STREQUAL "intentguide::kdl" OR dep STREQUAL "intentguide::pcl")
      list(APPEND private_deps "$<BUILD_INTERFACE:${dep}>")
      target_link_libraries(intentguide_${name} INTERFACE "$<INSTALL_INTERFACE:$<LINK_ONLY:${dep}>>")
    else()
      list(APPEND private_deps ${dep})
    endif()
  endforeach()
  target_link_libraries(intentguide_${name} PUBLIC ${ARG_PUBLIC_DEPS}
                        PRIVATE ${private_deps} $<BUILD_INTERFACE:intentguide::warnings>)
  set_target_properties(intentguide_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
endfunction()
