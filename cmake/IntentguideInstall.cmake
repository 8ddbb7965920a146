# Install and export rules (included last by the top-level CMakeLists.txt).
#   cmake --install build --prefix P
# installs the public libraries and headers, the CLI and the ROS node, the shipped models and
# config files, a CMake package (P/lib/cmake/intentguide, one export set per component) and a
# pkg-config file per component (P/lib/pkgconfig/intentguide-<component>.pc).
#
# A component's intentguide and third-party dependencies are read from its target's link
# interface, so the package config and the .pc files never disagree with the build.
include(CMakePackageConfigHelpers)

set(INTENTGUIDE_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/intentguide)
set(INTENTGUIDE_MODEL_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/intentguide/models)
set(INTENTGUIDE_CONFIG_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/intentguide/config)

# The public API: these libraries and their headers are installed and kept stable within a
# minor version. experiments, training, training_data and rosbag stay private to the build.
set(INTENTGUIDE_PUBLIC_COMPONENTS core yaml features intent keras guidance robot teleop runtime session sim report perception_core)
if(INTENTGUIDE_WITH_PCL)
  list(APPEND INTENTGUIDE_PUBLIC_COMPONENTS perception)
endif()

# Third-party target → key of the package config's find_dependency and the .pc file's Requires/Libs.
function(_intentguide_external target out_key)
  set(key "")
  if(target STREQUAL "Eigen3::Eigen")
    set(key Eigen3)
  elseif(target MATCHES "^fmt::")
    set(key fmt)
  elseif(target MATCHES "^nlohmann_json::")
    set(key nlohmann_json)
  elseif(target STREQUAL "yaml-cpp")
    set(key yaml-cpp)
  elseif(target MATCHES "^Threads::")
    set(key Threads)
  elseif(target MATCHES "^HDF5::")
    set(key HDF5)
  elseif(target STREQUAL "intentguide::kdl")
    set(key kdl)
  elseif(target STREQUAL "intentguide::pcl")
    set(key pcl)
  endif()
  set(${out_key} "${key}" PARENT_SCOPE)
endfunction()

# intentguide components and third-party keys that `component` links (public or link-only).
function(_intentguide_component_deps component out_deps out_ext)
  get_target_property(links intentguide_${component} INTERFACE_LINK_LIBRARIES)
  set(deps "")
  set(ext "")
  foreach(item IN LISTS links)
    if(item MATCHES "BUILD_INTERFACE" OR item STREQUAL "links-NOTFOUND")
      continue()  # build-only (warnings, the build's own kdl/pcl wrappers)
    endif()
    string(REGEX REPLACE "\\$<[A-Z_]+:" "" name "${item}")
    string(REPLACE ">" "" name "${name}")
    if(name MATCHES "^intentguide::(.+)$" AND CMAKE_MATCH_1 IN_LIST INTENTGUIDE_PUBLIC_COMPONENTS)
      list(APPEND deps ${CMAKE_MATCH_1})
      continue()
    endif()
    _intentguide_external("${name}" key)
    if(NOT key)
      message(FATAL_ERROR "intentguide::${component} links '${name}', which cmake/IntentguideInstall.cmake "
                          "does not know how to find for the installed package: add it to _intentguide_external")
    endif()
    list(APPEND ext ${key})
  endforeach()
  list(REMOVE_DUPLICATES deps)
  list(REMOVE_DUPLICATES ext)
  set(${out_deps} "${deps}" PARENT_SCOPE)
  set(${out_ext} "${ext}" PARENT_SCOPE)
endfunction()

# Dependency order (each component after those it links), deps and externals per component.
set(ordered "")
set(pending ${INTENTGUIDE_PUBLIC_COMPONENTS})
foreach(c IN LISTS INTENTGUIDE_PUBLIC_COMPONENTS)
  _intentguide_component_deps(${c} deps_${c} ext_${c})
endforeach()
while(pending)
  set(progress FALSE)
  foreach(c IN LISTS pending)
    set(ready TRUE)
    foreach(d IN LISTS deps_${c})
      if(NOT d IN_LIST ordered)
        set(ready FALSE)
      endif()
    endforeach()
    if(ready)
      list(APPEND ordered ${c})
      list(REMOVE_ITEM pending ${c})
      set(progress TRUE)
    endif()
  endforeach()
  if(NOT progress)
    message(FATAL_ERROR "intentguide components link each other in a cycle: ${pending}")
  endif()
endwhile()

# Third-party key → pkg-config Requires and extra Libs (Debian 12's .pc names).
set(_pc_requires_Eigen3 eigen3)
set(_pc_requires_fmt fmt)
set(_pc_requires_nlohmann_json nlohmann_json)
set(_pc_requires_yaml-cpp yaml-cpp)
set(_pc_requires_HDF5 hdf5)
set(_pc_requires_kdl orocos-kdl)
set(_pc_libs_Threads -pthread)
set(_pc_requires_pcl "")
foreach(p IN LISTS INTENTGUIDE_PCL_COMPONENTS)
  list(APPEND _pc_requires_pcl pcl_${p}-1.13)
endforeach()
file(RELATIVE_PATH INTENTGUIDE_PC_UP "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")

set(INTENTGUIDE_COMPONENT_TABLE "")
foreach(c IN LISTS ordered)
  install(TARGETS intentguide_${c} EXPORT intentguide-${c}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT intentguide-${c}-targets NAMESPACE intentguide:: DESTINATION ${INTENTGUIDE_CMAKE_INSTALL_DIR})
  string(APPEND INTENTGUIDE_COMPONENT_TABLE
         "set(_intentguide_deps_${c} ${deps_${c}})\nset(_intentguide_ext_${c} ${ext_${c}})\n")

  set(requires "")
  set(libs "")
  foreach(d IN LISTS deps_${c})
    list(APPEND requires intentguide-${d})
  endforeach()
  foreach(e IN LISTS ext_${c})
    list(APPEND requires ${_pc_requires_${e}})
    list(APPEND libs ${_pc_libs_${e}})
  endforeach()
  list(JOIN requires " " INTENTGUIDE_PC_REQUIRES)
  list(JOIN libs " " INTENTGUIDE_PC_LIBS)
  set(INTENTGUIDE_PC_NAME ${c})
  configure_file(${CMAKE_CURRENT_LIST_DIR}/templates/intentguide-component.pc.in
                 ${CMAKE_BINARY_DIR}/pkgconfig/intentguide-${c}.pc @ONLY)
  install(FILES ${CMAKE_BINARY_DIR}/pkgconfig/intentguide-${c}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
set(INTENTGUIDE_EXPORTED ${ordered})

# Public headers: the include/ tree of each component's folder (core's holds yaml's header,
# intent's keras's, perception's perception_core's), and the generated version header.
set(header_dirs "")
foreach(c IN LISTS ordered)
  get_target_property(src intentguide_${c} SOURCE_DIR)
  list(APPEND header_dirs ${src}/include)
endforeach()
list(REMOVE_DUPLICATES header_dirs)
foreach(dir IN LISTS header_dirs)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
endforeach()
set(INTENTGUIDE_PUBLIC_HEADER_DIRS ${header_dirs} ${INTENTGUIDE_GENERATED_INCLUDE_DIR})  # for Doxygen
install(FILES ${INTENTGUIDE_GENERATED_INCLUDE_DIR}/intentguide/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/intentguide)

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/templates/intentguide-config.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/intentguide-config.cmake
                              INSTALL_DESTINATION ${INTENTGUIDE_CMAKE_INSTALL_DIR}
                              PATH_VARS INTENTGUIDE_MODEL_INSTALL_DIR INTENTGUIDE_CONFIG_INSTALL_DIR)
# 0.x: minor releases may break the API, so a request for 0.3 accepts 0.3.y only.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/intentguide-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/intentguide-config.cmake ${CMAKE_BINARY_DIR}/cmake/intentguide-config-version.cmake
              ${CMAKE_CURRENT_LIST_DIR}/IntentguideWrappers.cmake
        DESTINATION ${INTENTGUIDE_CMAKE_INSTALL_DIR})

# Programs, models, configuration, documents. share/intentguide is also a ROS 1 package
# (package.xml, launch/, config/, the node linked in), found with ROS_PACKAGE_PATH=P/share.
install(TARGETS intentguide RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/models/ DESTINATION ${INTENTGUIDE_MODEL_INSTALL_DIR} FILES_MATCHING PATTERN "*.igm")
install(FILES ${CMAKE_SOURCE_DIR}/config/intentguide.yaml ${CMAKE_SOURCE_DIR}/config/perception.yaml
              ${CMAKE_SOURCE_DIR}/config/peers_improved_apf.yaml
        DESTINATION ${INTENTGUIDE_CONFIG_INSTALL_DIR})
if(TARGET intentguide_node)
  install(TARGETS intentguide_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${CMAKE_BINARY_DIR}/ros/intentguide/package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/intentguide)
  install(FILES ${CMAKE_SOURCE_DIR}/ros/launch/intentguide.launch DESTINATION ${CMAKE_INSTALL_DATADIR}/intentguide/launch)
  install(FILES ${CMAKE_SOURCE_DIR}/ros/config/intentguide_node.yaml DESTINATION ${INTENTGUIDE_CONFIG_INSTALL_DIR})
  file(RELATIVE_PATH node_link "/${CMAKE_INSTALL_DATADIR}/intentguide" "/${CMAKE_INSTALL_BINDIR}/intentguide_node")
  install(CODE "file(CREATE_LINK \"${node_link}\" \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/intentguide/intentguide_node\" SYMBOLIC)")
endif()
if(TARGET intentguide_ros2_node)
  install(TARGETS intentguide_ros2_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${CMAKE_SOURCE_DIR}/ros2/config/intentguide_ros2.yaml DESTINATION ${INTENTGUIDE_CONFIG_INSTALL_DIR})
  install(FILES ${CMAKE_SOURCE_DIR}/ros2/launch/intentguide.launch.py DESTINATION ${CMAKE_INSTALL_DATADIR}/intentguide/ros2/launch)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/ros2/idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/intentguide/ros2/idl)
endif()
# The console: its program and its page with the parts of three.js it loads (and three's licence).
install(TARGETS intentguide-console RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET console_web)
  set(web_dest ${CMAKE_INSTALL_DATADIR}/intentguide/console)
  install(FILES ${INTENTGUIDE_CONSOLE_WEB}/index.html ${INTENTGUIDE_CONSOLE_WEB}/app.js ${INTENTGUIDE_CONSOLE_WEB}/socket-worker.js
                ${INTENTGUIDE_CONSOLE_WEB}/style.css DESTINATION ${web_dest})
  install(FILES ${INTENTGUIDE_CONSOLE_WEB}/node_modules/three/build/three.module.js
                ${INTENTGUIDE_CONSOLE_WEB}/node_modules/three/build/three.core.js DESTINATION ${web_dest}/node_modules/three/build)
  install(DIRECTORY ${INTENTGUIDE_CONSOLE_WEB}/node_modules/three/examples/jsm/controls/
          DESTINATION ${web_dest}/node_modules/three/examples/jsm/controls)
  install(FILES ${INTENTGUIDE_CONSOLE_WEB}/node_modules/three/LICENSE ${INTENTGUIDE_CONSOLE_WEB}/node_modules/three/package.json
          DESTINATION ${web_dest}/node_modules/three)
endif()
install(FILES ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_SOURCE_DIR}/CHANGELOG.md ${CMAKE_SOURCE_DIR}/docs/ros2.md ${CMAKE_SOURCE_DIR}/docs/console.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The licence (BSD-3-Clause, as package.xml declares), also where Debian looks for it.
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright)
