# The subcommands are a library, so the tests can run them; main.cpp only dispatches.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(pem_cli STATIC ${cli_sources})
target_include_directories(pem_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pem_cli PUBLIC pem_renderer pem_api PRIVATE pem_warnings)
add_executable(pemrender main.cpp)
target_link_libraries(pemrender PRIVATE pem_cli pem_warnings)
target_compile_definitions(pemrender PRIVATE PEM_VERSION="${PROJECT_VERSION}")
