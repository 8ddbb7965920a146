intentguide_module(intent
  SOURCES src/network.cpp src/engine.cpp src/baselines.cpp src/evaluation.cpp
  PUBLIC_DEPS intentguide::core intentguide::features
  PRIVATE_DEPS fmt::fmt)
# The engine TU holds no Eigen types (ABI-safe to build for the host CPU alone).
if(INTENTGUIDE_NATIVE)
  set_source_files_properties(src/engine.cpp PROPERTIES COMPILE_OPTIONS "-march=native;-mprefer-vector-width=512;-O3")
else()
  set_source_files_properties(src/engine.cpp PROPERTIES COMPILE_OPTIONS "-O3")
endif()
