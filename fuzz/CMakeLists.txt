# libFuzzer targets (clang): cmake --preset fuzz && cmake --build --preset fuzz
# -> build-fuzz/bin/fuzz_<name>; seed corpora in fuzz/corpus/<name>.
foreach(name trial_csv model_file keras config)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_trial_csv PRIVATE intentguide::core)
target_link_libraries(fuzz_model_file PRIVATE intentguide::intent)
target_link_libraries(fuzz_keras PRIVATE intentguide::keras)
target_link_libraries(fuzz_config PRIVATE intentguide::runtime)
