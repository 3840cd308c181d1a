# One libFuzzer target per reader; scripts/fuzz.sh builds them (target capfit_fuzzers) and runs
# each for a bounded time, seeded by the sample and bad-input files (docs/reliability.md).
add_custom_target(capfit_fuzzers)
foreach(reader delimited imagej wpd_csv wpd_json manifest)
  add_executable(${reader}_fuzzer ${reader}_fuzzer.cc)
  target_link_libraries(${reader}_fuzzer PRIVATE capfit::readers)
  target_link_options(${reader}_fuzzer PRIVATE -fsanitize=fuzzer)
  add_dependencies(capfit_fuzzers ${reader}_fuzzer)
endforeach()
# The manifest fuzzer parses its inputs as the manifest of this folder, so that the profile files
# a seed names exist and a valid manifest can be reached.
target_compile_definitions(manifest_fuzzer PRIVATE
                           CAPFIT_FUZZ_FOLDER="${PROJECT_SOURCE_DIR}/tests/data/capsules/good")
