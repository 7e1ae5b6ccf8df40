# libFuzzer targets (preset `check`: clang with -fsanitize=fuzzer-no-link,address,undefined
# on everything, the targets linked with -fsanitize=fuzzer). Seed corpora come from
# fuzz/make_seeds.py; docs/reliability.md says how long each ran and what it found.
set(pem_fuzz_targets fuzz_probe fuzz_gltf fuzz_render_request fuzz_batch_manifest fuzz_multipart)
foreach(target ${pem_fuzz_targets})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE pem_api pem_renderer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# Debian's cpp-httplib is a prebuilt library: its multipart parser runs uninstrumented, so
# fuzz_multipart is guided by the service's own part handling and caught by ASan there.
target_link_libraries(fuzz_multipart PRIVATE pem_server)
add_custom_target(fuzz_targets DEPENDS ${pem_fuzz_targets})

# The suite runs each target for a minute from fresh seeds (made once, before any of them);
# the hour-long runs are by hand (docs/reliability.md).
if(BUILD_TESTING)
  find_program(PEM_FUZZ_PYTHON3 python3 HINTS /usr/bin REQUIRED)
  add_test(NAME fuzz.seeds
           COMMAND ${PEM_FUZZ_PYTHON3} fuzz/make_seeds.py ${CMAKE_BINARY_DIR}/seeds ../shared/assets
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz.seeds PROPERTIES FIXTURES_SETUP fuzz_seeds TIMEOUT 300)
  foreach(target ${pem_fuzz_targets})
    add_test(NAME fuzz.${target}_for_a_minute
             COMMAND ${CMAKE_COMMAND} -E env PEM_FUZZ_BUILD=${CMAKE_BINARY_DIR} fuzz/run_fuzz.sh 60 1 ${target}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(fuzz.${target}_for_a_minute PROPERTIES FIXTURES_REQUIRED fuzz_seeds TIMEOUT 300
                         # A minute each, known up front: started early, not left for the tail.
                         COST 60)
  endforeach()
endif()
