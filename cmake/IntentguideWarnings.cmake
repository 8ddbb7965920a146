# Warnings for the project's own targets only (third-party headers are SYSTEM).
add_library(intentguide_warnings INTERFACE)
add_library(intentguide::warnings ALIAS intentguide_warnings)
target_compile_options(intentguide_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  $<$<BOOL:${INTENTGUIDE_WERROR}>:-Werror>)

# intentguide_module(NAME SOURCES... DEPS ...): one library per concern, aliased intentguide::NAME.
function(intentguide_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(intentguide_${name} ${ARG_SOURCES})
  add_library(intentguide::${name} ALIAS intentguide_${name})
  target_include_directories(intentguide_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(intentguide_${name} PUBLIC ${ARG_PUBLIC_DEPS}
                        PRIVATE ${ARG_PRIVATE_DEPS} intentguide::warnings)
  set_target_properties(intentguide_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
