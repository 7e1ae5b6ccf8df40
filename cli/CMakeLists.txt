file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pemrender ${cli_sources})
target_link_libraries(pemrender PRIVATE pem_renderer pem_api pem_warnings)
target_compile_definitions(pemrender PRIVATE PEM_VERSION="${PROJECT_VERSION}")
