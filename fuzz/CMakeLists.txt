# libFuzzer targets (clang only; tools/fuzz.sh configures a clang build with
# -DFORAGE_FUZZ=ON). The libraries they reach are built with coverage
# instrumentation and ASan + UBSan (set at the top level).
foreach(target yaml_inputs checkpoint replay finished_trials study_records)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE forage_finished_trials forage_study_records forage_replay forage_sim forage_ga forage_core)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
