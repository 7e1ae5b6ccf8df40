# The core renderer: probes, PEM stacks, scenes, frames, images. No HTTP here.
file(GLOB_RECURSE renderer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pem_renderer STATIC ${renderer_sources})
target_include_directories(pem_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pem_renderer
  PUBLIC Vulkan::Vulkan glm::glm Threads::Threads
  PRIVATE pem_warnings pem_shaders pem_oiio TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
