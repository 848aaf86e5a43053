# libFuzzer harnesses (RIEMBEZ_FUZZ=ON, clang): one executable each, run by
# scripts/fuzz.sh from the seed corpora in fuzz/corpus/<harness>/.
foreach(harness fuzz_data_csv fuzz_config fuzz_interpolate)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE riembez::riembez)
  target_compile_options(${harness} PRIVATE ${RIEMBEZ_WARNINGS} -fsanitize=fuzzer)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
