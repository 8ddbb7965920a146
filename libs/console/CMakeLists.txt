# The browser operator console: protocol (checked client messages), engine (the session core
# with a virtual handle, in real time), server (civetweb: HTTP + WebSocket; only server.cpp
# includes it). Private to the build, driven by `intentguide console`.
# Debian 12's civetweb-config.cmake also imports /usr/bin/civetweb (package civetweb, not a
# dependency of libcivetweb-dev) and fails without it: the library is found directly.
find_path(INTENTGUIDE_CIVETWEB_INCLUDE civetweb.h REQUIRED)
find_library(INTENTGUIDE_CIVETWEB_LIBRARY civetweb REQUIRED)
add_library(intentguide_civetweb INTERFACE IMPORTED)
target_include_directories(intentguide_civetweb SYSTEM INTERFACE ${INTENTGUIDE_CIVETWEB_INCLUDE})
target_link_libraries(intentguide_civetweb INTERFACE ${INTENTGUIDE_CIVETWEB_LIBRARY})
intentguide_module(console
  SOURCES src/protocol.cpp src/engine.cpp src/server.cpp
  PUBLIC_DEPS intentguide::session intentguide::sim intentguide::runtime intentguide::core
  PRIVATE_DEPS intentguide_civetweb nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)

# The page: console/web copied into build/console-web, three.js installed there from npm at
# build time (package-lock.json pins it) and served from there, never from a CDN.
set(web_src ${CMAKE_SOURCE_DIR}/console/web)
set(INTENTGUIDE_CONSOLE_WEB ${CMAKE_BINARY_DIR}/console-web CACHE INTERNAL "the console's page, built")
foreach(f index.html app.js socket-worker.js style.css)
  configure_file(${web_src}/${f} ${INTENTGUIDE_CONSOLE_WEB}/${f} COPYONLY)
endforeach()
find_program(INTENTGUIDE_NPM npm)
if(INTENTGUIDE_NPM)
  set(three ${INTENTGUIDE_CONSOLE_WEB}/node_modules/three/build/three.module.js)
  add_custom_command(OUTPUT ${three}
                     COMMAND ${CMAKE_COMMAND} -E copy ${web_src}/package.json ${web_src}/package-lock.json ${INTENTGUIDE_CONSOLE_WEB}/
                     COMMAND ${INTENTGUIDE_NPM} ci --no-audit --no-fund --loglevel=error --prefix ${INTENTGUIDE_CONSOLE_WEB}
                     COMMAND ${CMAKE_COMMAND} -E touch ${three}
                     DEPENDS ${web_src}/package.json ${web_src}/package-lock.json
                     COMMENT "npm ci: three.js for the console page")
  add_custom_target(console_web ALL DEPENDS ${three})
else()
  message(WARNING "npm not found: the console page's three.js is not installed (intentguide console will say so)")
endif()
