# Third-party dependencies, all from Debian 12 packages (see ../shared/DEPENDENCIES.md).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)  # Keras import only

# Orocos KDL 1.5 exports variables only: wrap them in an imported target.
find_package(orocos_kdl REQUIRED)
if(NOT TARGET intentguide::kdl)
  find_library(INTENTGUIDE_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl REQUIRED)
  add_library(intentguide_kdl INTERFACE)
  add_library(intentguide::kdl ALIAS intentguide_kdl)
  target_link_libraries(intentguide_kdl INTERFACE ${INTENTGUIDE_KDL_LIBRARY} Eigen3::Eigen)
  target_include_directories(intentguide_kdl SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
endif()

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
  find_package(PCL 1.13 REQUIRED COMPONENTS common io filters segmentation search kdtree features surface sample_consensus)
  if(NOT TARGET intentguide::pcl)
    add_library(intentguide_pcl INTERFACE)
    add_library(intentguide::pcl ALIAS intentguide_pcl)
    target_include_directories(intentguide_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
    target_link_libraries(intentguide_pcl INTERFACE ${PCL_LIBRARIES})
    target_compile_definitions(intentguide_pcl INTERFACE ${PCL_DEFINITIONS})
  endif()
endif()
