# The HTTP service: routes over the same pem_api calls as the command line.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# CRC-32 for the zip archives of batch outputs.
find_package(ZLIB REQUIRED)
file(GLOB server_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pem_server STATIC ${server_sources})
target_include_directories(pem_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pem_server PUBLIC pem_api PkgConfig::HTTPLIB Threads::Threads PRIVATE ZLIB::ZLIB pem_warnings)
target_compile_definitions(pem_server PRIVATE PEM_VERSION="${PROJECT_VERSION}")
