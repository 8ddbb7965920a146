# Targets for the two Debian dependencies that export none: Orocos KDL 1.5 (variables only) and
# PCL 1.13 (per-library targets plus include dirs and definitions in variables). Included by
# the build (IntentguideDependencies.cmake) and by the installed package config, so both make
# the same intentguide::kdl / intentguide::pcl from the same find_package results.
macro(intentguide_wrap_kdl)
  if(NOT TARGET intentguide::kdl)
    find_library(INTENTGUIDE_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl REQUIRED)
    add_library(intentguide::kdl INTERFACE IMPORTED)
    target_link_libraries(intentguide::kdl INTERFACE ${INTENTGUIDE_KDL_LIBRARY} Eigen3::Eigen)
    target_include_directories(intentguide::kdl SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
  endif()
endmacro()

# The PCL libraries the perception pipeline uses.
set(INTENTGUIDE_PCL_COMPONENTS common io filters segmentation search kdtree features surface sample_consensus)
macro(intentguide_wrap_pcl)
  if(NOT TARGET intentguide::pcl)
    add_library(intentguide::pcl INTERFACE IMPORTED)
    target_include_directories(intentguide::pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
    target_link_libraries(intentguide::pcl INTERFACE ${PCL_LIBRARIES})
    target_compile_definitions(intentguide::pcl INTERFACE ${PCL_DEFINITIONS})
  endif()
endmacro()
