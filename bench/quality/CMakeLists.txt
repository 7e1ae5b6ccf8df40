# The pieces of bench_quality, a library so the tests can check them one by one.
file(GLOB bench_quality_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pem_bench STATIC ${bench_quality_sources})
target_include_directories(pem_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pem_bench PUBLIC pem_renderer pem_api PRIVATE CLI11::CLI11 pem_warnings)
# Parsed once, not per file (2.5 s a file alone).
target_precompile_headers(pem_bench PRIVATE <nlohmann/json.hpp>)
