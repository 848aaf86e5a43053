# The fuzz harnesses. In the fuzz build (RIEMBEZ_FUZZ=ON, clang) each is a
# libFuzzer executable, run by scripts/fuzz.sh from its seed corpus
# fuzz/corpus/<harness>/. In any build with tests each is also linked with
# replay_main.cpp as replay_<harness>, which runs given inputs through the
# same contract checks and times them: ctest replays the committed seeds and
# findings, and scripts/fuzz.sh replays the fuzzer's corpus with a Release
# build's replay binaries.
set(RIEMBEZ_FUZZ_HARNESSES fuzz_data_csv fuzz_config fuzz_interpolate)
foreach(harness ${RIEMBEZ_FUZZ_HARNESSES})
  if(RIEMBEZ_FUZZ)
    add_executable(${harness} ${harness}.cpp)
    target_link_libraries(${harness} PRIVATE riembez::riembez)
    target_compile_options(${harness} PRIVATE ${RIEMBEZ_WARNINGS} -fsanitize=fuzzer)
    target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
  endif()
  if(RIEMBEZ_BUILD_TESTS)
    add_executable(replay_${harness} ${harness}.cpp replay_main.cpp)
    target_link_libraries(replay_${harness} PRIVATE riembez::riembez)
    target_compile_options(replay_${harness} PRIVATE ${RIEMBEZ_WARNINGS})
  endif()
endforeach()

if(RIEMBEZ_BUILD_TESTS)
  # The contract checks, with a limit per input that only a hang reaches
  # (tests check correctness, not speed): 30 s in Release, 120 s in the
  # sanitizer build, which is 20-50x slower on the numerics. The fuzzers'
  # 1 s limit is checked by scripts/fuzz.sh's Release replay, on an idle
  # machine rather than beside the rest of the suite.
  if(RIEMBEZ_SANITIZE)
    set(RIEMBEZ_REPLAY_LIMIT 120)
  else()
    set(RIEMBEZ_REPLAY_LIMIT 30)
  endif()
  # findings/<prefix>-*: the inputs each harness found (fuzz/findings/README.md).
  set(prefix_fuzz_data_csv data-csv)
  set(prefix_fuzz_config config)
  set(prefix_fuzz_interpolate interpolate)
  foreach(harness ${RIEMBEZ_FUZZ_HARNESSES})
    file(GLOB findings CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/findings/${prefix_${harness}}-*)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness} ${findings})
    add_test(NAME fuzz.${harness}.SeedsAndFindingsHoldTheContractAndDoNotHang
      COMMAND replay_${harness} --max-seconds ${RIEMBEZ_REPLAY_LIMIT} ${inputs})
    set_tests_properties(fuzz.${harness}.SeedsAndFindingsHoldTheContractAndDoNotHang PROPERTIES LABELS fuzz)
  endforeach()
endif()
