intentguide_module(intent
  SOURCES src/network.cpp src/engine.cpp src/baselines.cpp src/fusion.cpp src/evaluation.cpp src/model_file.cpp src/lstm_predictor.cpp src/trajectron.cpp src/fma_peak.cpp src/methods.cpp
  PUBLIC_DEPS intentguide::core intentguide::features
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json)
# Where shippedModel() looks after INTENTGUIDE_MODELS and <executable>/../share/intentguide/models:
# this source tree's models/, then the configured install prefix's.
set_source_files_properties(src/methods.cpp PROPERTIES COMPILE_DEFINITIONS
  "INTENTGUIDE_MODEL_DIR=\"${CMAKE_SOURCE_DIR}/models\";INTENTGUIDE_INSTALLED_MODEL_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/intentguide/models\"")
# The engine TU holds no Eigen types (ABI-safe to build for the host CPU alone).
if(INTENTGUIDE_NATIVE)
  set_source_files_properties(src/engine.cpp src/fma_peak.cpp PROPERTIES COMPILE_OPTIONS "-march=native;-mprefer-vector-width=512;-O3")
else()
  set_source_files_properties(src/engine.cpp PROPERTIES COMPILE_OPTIONS "-O3")
endif()

# Keras HDF5 import in its own target: only the importer and the CLI need HDF5.
add_library(intentguide_keras src/keras_import.cpp)
add_library(intentguide::keras ALIAS intentguide_keras)
target_link_libraries(intentguide_keras PUBLIC intentguide::intent PRIVATE HDF5::HDF5 fmt::fmt nlohmann_json::nlohmann_json
                      $<BUILD_INTERFACE:intentguide::warnings>)
set_target_properties(intentguide_keras PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME keras)
