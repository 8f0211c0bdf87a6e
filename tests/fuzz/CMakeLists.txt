# libFuzzer harnesses of the parsers (WVBI_FUZZ=ON, clang): one per parser,
# run by tests/fuzz/fuzz.py (README.md beside this file).
set(WVBI_FUZZ_HARNESSES fuzz_scenario fuzz_modes fuzz_vehicle fuzz_replay fuzz_accel)
foreach(h ${WVBI_FUZZ_HARNESSES})
  add_executable(${h} ${h}.c)
  target_include_directories(${h} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${h} PRIVATE WVBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${h} PRIVATE wvbi_lib)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer)
endforeach()
# The harnesses and the sanitizer build of the command (for the CLI mutator).
add_custom_target(fuzz_all DEPENDS ${WVBI_FUZZ_HARNESSES} wvbi)
