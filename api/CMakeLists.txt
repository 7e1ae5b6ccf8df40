# The render-request schema and its parser, and the image diff gate (image_diff.hpp): what
# the command line and the service share. Every .cpp here is part of it.
file(GLOB api_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pem_api STATIC ${api_sources})
target_include_directories(pem_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pem_api PUBLIC pem_renderer pem_reference nlohmann_json::nlohmann_json PRIVATE pem_warnings)
# Batch items hash the renderer's version with each request (--resume).
target_compile_definitions(pem_api PRIVATE PEM_VERSION="${PROJECT_VERSION}")
# Parsed once, not per file (2.5 s a file alone).
target_precompile_headers(pem_api PRIVATE <nlohmann/json.hpp>)
