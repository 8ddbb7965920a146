# A Debian package of the installed tree: cpack -G DEB in the build folder, then
#   dpkg -i build/intentguide_<version>_amd64.deb
# puts intentguide and intentguide_node on the PATH, the models and configs in
# /usr/share/intentguide and the CMake/pkg-config package in /usr/lib. Runtime libraries come
# from dpkg-shlibdeps; the -dev packages are what the package config's find_dependency needs.
# With INTENTGUIDE_NATIVE=ON (the default) the LSTM kernel is built for this CPU: configure a
# package for other machines with -DINTENTGUIDE_NATIVE=OFF.
set(CPACK_PACKAGE_NAME intentguide)
set(CPACK_PACKAGE_VENDOR "intentguide developers")
set(CPACK_PACKAGE_CONTACT "intentguide developers <dev@intentguide.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_DESCRIPTION "C++20 shared-control teleoperation: intent recognition (fusion filter, LSTM engine) and
 potential-field guidance for a haptic handle driving a UR5, with the CLI, the ROS 1 node, the
 shipped models and an installed CMake / pkg-config package of the public libraries.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR}/package)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4), libfmt-dev, nlohmann-json3-dev (>= 3.11), libyaml-cpp-dev, liborocos-kdl-dev")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libhdf5-dev, libpcl-dev (>= 1.13)")
include(CPack)
