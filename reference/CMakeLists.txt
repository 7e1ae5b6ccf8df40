# The reference tracer: the exact per-pixel integral PEM approximates, on the CPU with Embree,
# so the speed-accuracy trade can be measured against ground truth.
find_package(embree 3 CONFIG REQUIRED)
file(GLOB_RECURSE reference_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pem_reference STATIC ${reference_sources})
target_include_directories(pem_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pem_reference PUBLIC pem_renderer PRIVATE embree pem_warnings)
