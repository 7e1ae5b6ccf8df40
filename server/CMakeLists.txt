# The HTTP service: routes over the same pem_api calls as the command line.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# CRC-32 for the zip archives of batch outputs.
find_package(ZLIB REQUIRED)
file(GLOB server_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The page (server/web/) as byte arrays in the library: the binary serves it from anywhere.
file(GLOB web_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
set(web_assets_data ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp)
add_custom_command(
  OUTPUT ${web_assets_data}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web -DOUTPUT=${web_assets_data}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${web_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the page (server/web)"
  VERBATIM)
add_library(pem_server STATIC ${server_sources} ${web_assets_data})
target_include_directories(pem_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pem_server PUBLIC pem_api PkgConfig::HTTPLIB Threads::Threads PRIVATE ZLIB::ZLIB pem_warnings)
target_compile_definitions(pem_server PRIVATE PEM_VERSION="${PROJECT_VERSION}")
# Parsed once, not per file (2 to 2.5 s a file each).
target_precompile_headers(pem_server PRIVATE <nlohmann/json.hpp> <httplib.h>)
