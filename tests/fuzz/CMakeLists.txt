# The fuzz targets (docs/reliability.md). In every build: fuzz_replay_TARGET
# runs the committed corpus and every regression input once (a ctest). With
# -DCEMCD_FUZZ=ON (clang): fuzz_TARGET, the libFuzzer program.
foreach(target case_file checkpoint)
  add_executable(fuzz_replay_${target} fuzz_${target}.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${target} PRIVATE cemcd_cli)
  add_test(NAME fuzz_regressions.${target}
           COMMAND fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz_regressions.${target} PROPERTIES TIMEOUT 300)
  if(CEMCD_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE cemcd_cli)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
