# The subcommands are a library, so the tests can run them; main.cpp only dispatches.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(pem_cli STATIC ${cli_sources})
target_include_directories(pem_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(CLI11 CONFIG REQUIRED)
target_link_libraries(pem_cli PUBLIC pem_renderer pem_api pem_server CLI11::CLI11 PRIVATE pem_warnings)
add_executable(pemrender main.cpp)
target_link_libraries(pemrender PRIVATE pem_cli pem_warnings)
target_compile_definitions(pem_cli PRIVATE PEM_VERSION="${PROJECT_VERSION}")
# Parsed once, not per file (about 2.5 s a file each).
target_precompile_headers(pem_cli PRIVATE <nlohmann/json.hpp> <CLI/CLI.hpp>)
