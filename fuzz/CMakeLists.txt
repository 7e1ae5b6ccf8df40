# libFuzzer targets (preset `fuzz`: clang with -fsanitize=fuzzer-no-link,address,undefined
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
