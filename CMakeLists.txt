cmake_minimum_required(VERSION 3.25)
project(pemrender VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PEM_WERROR "Treat compiler warnings as errors" $ENV{CI})
option(PEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (LSan on)" OFF)
option(PEM_FUZZ "Build the libFuzzer targets (clang): everything instrumented for libFuzzer's coverage" OFF)

add_library(pem_warnings INTERFACE)
target_compile_options(pem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # Vulkan create-infos are written {sType} with the rest zeroed on purpose.
  -Wno-missing-field-initializers)
if(PEM_WERROR)
  target_compile_options(pem_warnings INTERFACE -Werror)
endif()
if(PEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PEM_FUZZ)
  # The targets link -fsanitize=fuzzer themselves; everything else only carries the coverage.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Vulkan REQUIRED)
# Debian's OpenImageIO CMake config names /usr/include/opencv4 even without OpenCV
# installed, so the library is located directly.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
find_package(Imath CONFIG REQUIRED)
add_library(pem_oiio INTERFACE)
target_include_directories(pem_oiio INTERFACE ${OIIO_INCLUDE_DIR})
target_link_libraries(pem_oiio INTERFACE ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY} Imath::Imath)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

include(cmake/shaders.cmake)

add_subdirectory(shaders)
add_subdirectory(renderer)
add_subdirectory(reference)
add_subdirectory(api)
add_subdirectory(cli)
add_subdirectory(server)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
if(PEM_FUZZ)
  add_subdirectory(fuzz)
endif()
