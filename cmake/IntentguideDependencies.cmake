# Third-party dependencies, all from Debian 12 packages (see ../shared/DEPENDENCIES.md).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)  # Keras import only

include(IntentguideWrappers)
# Orocos KDL 1.5 exports variables only: wrapped in intentguide::kdl.
find_package(orocos_kdl REQUIRED)
intentguide_wrap_kdl()

if(INTENTGUIDE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(INTENTGUIDE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

if(INTENTGUIDE_WITH_TORCH)
  # Debian's libtorch-dev 1.13; uses the system libblas.so.3 (install OpenBLAS).
  find_package(Torch REQUIRED)
endif()

if(INTENTGUIDE_WITH_PCL)
  # PCL 1.13: only the perception module links this (its headers cost 0.5 GB per TU).
  find_package(PCL 1.13 REQUIRED COMPONENTS ${INTENTGUIDE_PCL_COMPONENTS})
  intentguide_wrap_pcl()
endif()
