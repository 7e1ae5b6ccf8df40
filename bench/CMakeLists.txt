# Benchmarks are programs, not tests: run them by hand, compare ratios within one run.
add_subdirectory(quality)

foreach(name bench_pem bench_render)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pem_renderer pem_api pem_warnings)
  target_compile_definitions(${name} PRIVATE PEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

add_executable(bench_quality bench_quality.cpp)
target_link_libraries(bench_quality PRIVATE pem_bench pem_warnings)
