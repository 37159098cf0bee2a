# Fuzz targets (docs/hardening.md, "Fuzzing"). Each target is one function,
# LLVMFuzzerTestOneInput, built two ways:
#  - <target>_replay, in every build: replays the seed corpus and the
#    regression inputs (tests/fuzz/regressions/) as a unit test;
#  - <target>, with FORMATION_BUILD_FUZZERS=ON and clang: the libFuzzer
#    binary (deploy/fuzz.sh runs each for a bounded time under ASan/UBSan).
set(_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_targets scenario operator_command dds_sample)
set(_scenario_libs formation::model)
set(_operator_command_libs formation_operator_commands formation::model)
set(_dds_sample_libs formation::dds)

add_executable(make_dds_seeds make_dds_seeds.cpp)
target_link_libraries(make_dds_seeds PRIVATE formation::dds formation::compiler_options)
target_compile_definitions(make_dds_seeds PRIVATE
  FORMATION_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/paper-six-uav.yaml")

foreach(_t IN LISTS _targets)
  set(_defs FORMATION_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/paper-six-uav.yaml")
  if(FORMATION_BUILD_FUZZERS)
    add_executable(${_t}_fuzzer ${_t}_fuzzer.cpp)
    target_link_libraries(${_t}_fuzzer PRIVATE ${_${_t}_libs} formation::compiler_options)
    target_link_options(${_t}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${_t}_fuzzer PRIVATE ${_defs})
  endif()
  add_executable(${_t}_replay ${_t}_fuzzer.cpp replay_main.cpp)
  target_link_libraries(${_t}_replay PRIVATE ${_${_t}_libs} formation::compiler_options)
  target_compile_definitions(${_t}_replay PRIVATE ${_defs})
endforeach()

# The seed corpora: shipped scenarios and test inputs, serialized samples.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/seeds/dds_sample/state
  COMMAND make_dds_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/dds_sample
  DEPENDS make_dds_seeds VERBATIM)
add_custom_target(fuzz_seeds ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/seeds/dds_sample/state)

add_test(NAME fuzz_replay_scenario
  COMMAND scenario_replay ${PROJECT_SOURCE_DIR}/deploy/scenarios ${_fuzz_dir}/regressions/scenario)
add_test(NAME fuzz_replay_operator_command
  COMMAND operator_command_replay ${_fuzz_dir}/seeds/operator_command ${_fuzz_dir}/regressions/operator_command)
add_test(NAME fuzz_replay_dds_sample
  COMMAND dds_sample_replay ${CMAKE_CURRENT_BINARY_DIR}/seeds/dds_sample ${_fuzz_dir}/regressions/dds_sample)
set_tests_properties(fuzz_replay_scenario fuzz_replay_operator_command fuzz_replay_dds_sample
  PROPERTIES LABELS "unit" ${COMPUTES})
