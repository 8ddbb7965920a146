# The dataset builder is torch-free; the trainer is the only TU that includes LibTorch.
intentguide_module(training_data
  SOURCES src/dataset.cpp
  PUBLIC_DEPS intentguide::core intentguide::features)
if(INTENTGUIDE_WITH_TORCH)
  intentguide_module(training
    SOURCES src/trainer.cpp
    PUBLIC_DEPS intentguide::training_data intentguide::intent
    PRIVATE_DEPS ${TORCH_LIBRARIES} fmt::fmt)
  # LibTorch's headers trip our warning set; keep them out of it.
  target_include_directories(intentguide_training SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
  target_compile_options(intentguide_training PRIVATE -Wno-error -Wno-conversion -Wno-old-style-cast -Wno-shadow -Wno-pedantic)
endif()
