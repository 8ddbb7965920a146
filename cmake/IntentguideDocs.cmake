# The API reference of the installed (public) headers: cmake --build build --target docs
# writes build/docs/api/html/index.html. Any Doxygen warning fails the target.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  list(JOIN INTENTGUIDE_PUBLIC_HEADER_DIRS " " INTENTGUIDE_DOXYGEN_INPUT)
  configure_file(${CMAKE_SOURCE_DIR}/docs/Doxyfile.in ${CMAKE_BINARY_DIR}/docs/Doxyfile @ONLY)
  add_custom_target(docs COMMAND Doxygen::doxygen ${CMAKE_BINARY_DIR}/docs/Doxyfile
                    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    COMMENT "API reference: ${CMAKE_BINARY_DIR}/docs/api/html/index.html" VERBATIM)
endif()
