# libFuzzer targets (preset `fuzz`: clang with -fsanitize=fuzzer-no-link,address,undefined
# on everything, the targets linked with -fsanitize=fuzzer). Seed corpora come from
# fuzz/make_seeds.py; docs/reliability.md says how long each ran and what it found.
foreach(target fuzz_probe fuzz_gltf fuzz_render_request)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE pem_api pem_renderer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_targets DEPENDS fuzz_probe fuzz_gltf fuzz_render_request)
